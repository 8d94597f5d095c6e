// Internal to the studies library: the short constructors the registries write their checks
// with (registry.cpp, stress_studies.cpp, settling_phantom_studies.cpp,
// work_precision_studies.cpp).
#pragma once

#include "multigrain/studies/studies.hpp"

namespace multigrain::studies::detail {

inline Check bound(std::string field, std::string norm, double value, std::string reason,
                   std::map<std::string, std::string> where = {}) {
  return {CheckKind::kBound, std::move(field), std::move(norm), value, 0.0,
          std::move(where),  std::move(reason)};
}
inline Check at_least(std::string field, std::string norm, double value, std::string reason,
                      std::map<std::string, std::string> where = {}) {
  return {CheckKind::kAtLeast, std::move(field), std::move(norm), value, 0.0,
          std::move(where),    std::move(reason)};
}
inline Check order(std::string field, std::string norm, double expected, double tolerance,
                   std::string reason, std::map<std::string, std::string> where = {}) {
  return {CheckKind::kOrder, std::move(field), std::move(norm),  expected,
          tolerance,         std::move(where), std::move(reason)};
}
inline Check conserved(std::string quantity, double value, std::string reason) {
  return {CheckKind::kConservation, std::move(quantity), "", value, 0.0, {}, std::move(reason)};
}
inline Check list_bound(std::string list, std::vector<int> items, double value, std::string reason,
                        std::map<std::string, std::string> where = {}) {
  return {CheckKind::kListBound, std::move(list), "", value, 0.0, std::move(where),
          std::move(reason),     std::move(items)};
}
inline Check list_at_least(std::string list, std::vector<int> items, double value,
                           std::string reason, std::map<std::string, std::string> where = {}) {
  return {CheckKind::kListAtLeast, std::move(list), "", value, 0.0, std::move(where),
          std::move(reason),       std::move(items)};
}
/// Every resolved settling front at every output, by the criterion of the settling work: within
/// 1 % of its fall once it has fallen >= 15 local particle spacings (the front is read to a
/// fraction of a spacing, so a relative bound means something only once the fall spans many),
/// within 0.6 of a spacing before.
inline Check fronts(std::string reason) {
  Check c{CheckKind::kFronts, "front", "", 0.01, 0.6, {}, std::move(reason)};
  return c;
}
/// A check that fails today, known and tracked: the study passes while it fails.
inline Check known_failure(Check c, std::string where_tracked) {
  c.known_failure = std::move(where_tracked);
  return c;
}
/// Each species' profile error, L1 in units of the reference's peak eps_j, at every output.
inline Check profiles(double bound, std::string reason) {
  Check c = list_bound("eps_error_of_peak", {}, bound, std::move(reason));
  c.every_output = true;
  return c;
}
/// The error norm of `field` agrees across the runs (all fields and the final state bit for bit
/// when `field` is empty and relative is 0).
inline Check same_norm(std::string field, std::string norm, double relative, std::string reason) {
  return {CheckKind::kSameAcrossRuns, std::move(field), std::move(norm), relative, 0.0, {},
          std::move(reason)};
}
/// The simulated field itself agrees particle by particle across the runs.
inline Check same_field(std::string field, double relative, std::string reason) {
  return {CheckKind::kSameFields, std::move(field), "", relative, 0.0, {}, std::move(reason)};
}
/// The density offset removed from `field` agrees with the brute-force lattice sum.
inline Check lattice_offset(std::string field, double relative, std::string reason,
                            std::map<std::string, std::string> where = {}) {
  return {CheckKind::kOffset, std::move(field), "", relative, 0.0,
          std::move(where),   std::move(reason)};
}
/// An order judged on its lower edge only, for the reason the check states.
inline Check one_sided(Check c) {
  c.one_sided = true;
  return c;
}
/// An order fitted only from resolution `from` on, past a pre-asymptotic start.
inline Check fitted_from(Check c, double from) {
  c.fit_from = from;
  return c;
}
/// A bound that may sit within 10 % of the measured value, and why.
inline Check tight(Check c, std::string why) {
  c.tight_reason = std::move(why);
  return c;
}

/// Every run a stress cell (kSane): finishes with finite errors and eps_j in [0, 1).
inline Check sane(std::string reason) {
  return {CheckKind::kSane, "", "", 0.0, 0.0, {}, std::move(reason)};
}
/// A check judged only on the runs whose labels match `where`.
inline Check only(Check c, std::map<std::string, std::string> where) {
  c.where = std::move(where);
  return c;
}

/// The stress matrix (stress_studies.cpp).
std::vector<Study> stress_studies();
/// The 3D settling column beside Phantom, like for like (settling_phantom_studies.cpp).
std::vector<Study> settling_phantom_studies();
/// One method family per study, timed (work_precision_studies.cpp).
std::vector<Study> work_precision_studies();

}  // namespace multigrain::studies::detail
