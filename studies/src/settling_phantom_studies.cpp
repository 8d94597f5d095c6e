// The 3D settling column beside Phantom, like for like: Phantom's dustsettle column (its
// close-packed lattice npartx across a 2 H box, 24 layers deep, stretched in z; gas to the dust
// top; quintic kernel at hfact 1; not relaxed), its ten grain sizes and dust-to-gas ratios and its
// numerics (s = sqrt(eps/(1 - eps)), no flux limiter), half an orbit at 50 au, at several npartx.
// Each species' eps_j L1 is judged against Phantom's own dump of the same case, read by
// `multigrain check settling` against the same reference (benchmarks/phantom/README.md says how
// the dumps were made), and its order of convergence against the first order of a front smeared
// over h.
#include <array>

#include "check_builders.hpp"

namespace multigrain::studies::detail {
namespace {

// Phantom's ten grain sizes (the centres of its log bins from 0.1 um to 1 cm, in um) and
// dust-to-gas ratios, and its midplane gas density (g/cm^3), as `check` reads them from its dump.
const char* kSizes =
    "0.1778279410038923,0.5623413251903491,1.778279410038923,5.62341325190349,17.78279410038923,"
    "56.2341325190349,177.82794100389228,562.341325190349,1778.2794100389228,5623.41325190349";
const char* kDtg =
    "2.4938818942077042e-05,4.4348188235392486e-05,7.886347001152705e-05,0.00014024128492571064,"
    "0.0002493881894207405,0.0004434818823538338,0.0007886347001151521,0.0014024128492567008,"
    "0.002493881894207246,0.004434818823539006";
const char* kRhog0 = "5.941031250291511e-13";
const std::array<const char*, 10> kSpeciesName = {"0.178 um", "0.562 um", "1.78 um", "5.62 um",
                                                  "17.8 um",  "56.2 um",  "178 um",  "562 um",
                                                  "1.78 mm",  "5.62 mm"};

/// Phantom's eps_j L1 (j = 1..10) at one npartx, against a reference of `cells` cells.
struct PhantomErrors {
  const char* n;
  std::array<double, 10> L1;
};

std::map<std::string, std::string> column_params(const char* cells) {
  return {{"dim", "3"},      {"column", "phantom"},    {"Lxy", "2"},
          {"zgas", "3"},     {"kernel", "quintic"},    {"hfact", "1"},
          {"relax", "0"},    {"variable", "sqrt-dtg"}, {"dust-flux-limit", "off"},
          {"orbits", "0.5"}, {"outputs", "0"},         {"sizes", kSizes},
          {"dtg", kDtg},     {"rhog0", kRhog0},        {"reference-cells", cells}};
}

std::string field(int j) {
  return "eps" + std::to_string(j);
}

/// The largest grains (178 um to 5.62 mm) have fallen many particle spacings: their error is
/// the smeared front's, first order in h (as the 1D column's profile error, 0.9 % at 400
/// particles and 0.4 % at 800).
constexpr int kFirstFallen = 7;

const char* kDustMass =
    "s = sqrt(eps/(1 - eps)) is evolved, not eps: each species' dust mass is kept to the "
    "time-integration error, second order or better in the step (the 5.62 mm grains at npartx "
    "8: 1.4e-5, 4.3e-6, 6.6e-7 at the step, its half and its quarter). It grows with npartx as "
    "the top's steps shrink less than its stopping times' share of them (1.4e-5, 2.1e-5, 6.7e-5, "
    "1.0e-4 at 8, 16, 32, 48: ~n^1.1, 2e-4 extrapolated to the paper's 670 800 particles, "
    "npartx 89): 1e-4 up to 16, 5e-4 up to 48";

/// Checks and peers of one study: per npartx, the fallen grains within Phantom's error (the
/// smaller grains, whose fronts have not left the top, as a known failure where ours is above);
/// the fallen grains' order.
void add_phantom_checks(Study& s, const std::vector<PhantomErrors>& phantom,
                        const std::vector<std::array<bool, 10>>& known_above,
                        double dust_mass_bound) {
  for (std::size_t r = 0; r < phantom.size(); ++r) {
    const PhantomErrors& p = phantom[r];
    for (int j = 1; j <= 10; ++j) {
      const std::string why =
          std::string(kSpeciesName[std::size_t(j - 1)]) + " at npartx " + p.n +
          ": no worse than Phantom's own L1 on the same column, read by check against the "
          "same reference (the goal of issue 32, a comparison and not an error model)";
      Check c = tight(only(bound(field(j), "L1", p.L1[std::size_t(j - 1)], why), {{"n", p.n}}),
                      "the bound is Phantom's error, which ours matches to within 5-20 %");
      if (known_above[r][std::size_t(j - 1)])
        c = known_failure(std::move(c), "issue 32: settling as accurate as it is fast");
      s.checks.push_back(std::move(c));
      if (j >= kFirstFallen || std::string(p.n) == "16")
        s.peers.push_back({.code = "Phantom",
                           .field = field(j),
                           .norm = "L1",
                           .value = p.L1[std::size_t(j - 1)],
                           .source = std::string("Phantom f68ddd7 (10-grain patch), npartx ") +
                                     p.n + ", its dump read by multigrain check",
                           .where = {{"n", p.n}}});
    }
  }
  for (int j = kFirstFallen; j <= 10; ++j)
    s.checks.push_back(known_failure(
        order(field(j), "L1", 1.0, 0.3,
              std::string(kSpeciesName[std::size_t(j - 1)]) +
                  ": first order, a front smeared over h (the 1D column's profile error "
                  "converges so). Not yet here, in either code (Phantom 0.3-0.6 from npartx 8 to "
                  "32): behind each front the exact eps_j rises in a cusp (5.62 mm: from 6.2e-3 "
                  "at 1.10 H to 8.9e-3 at the front, 1.28 H) that h, ~0.1 H there at npartx 32, "
                  "does not resolve, and the missing cusp is most of the L1"),
        "issue 32: settling as accurate as it is fast"));
  s.checks.push_back(conserved("dust_mass", dust_mass_bound, kDustMass));
}

}  // namespace

std::vector<Study> settling_phantom_studies() {
  std::vector<Study> out;
  // Phantom's errors against a reference of 800 cells (quick) and 1600 (full).
  const std::vector<PhantomErrors> quick_phantom = {
      {"8",
       {1.33e-08, 2.43e-08, 4.65e-08, 1.12e-07, 3.84e-07, 1.83e-06, 1.87e-05, 4.37e-05, 1.38e-04,
        4.02e-04}},
      {"16",
       {1.02e-08, 1.92e-08, 3.99e-08, 1.06e-07, 3.91e-07, 1.96e-06, 1.29e-05, 3.08e-05, 8.47e-05,
        2.95e-04}}};
  Study quick{
      .name = "settling-3d-phantom",
      .scene = "settling",
      .summary =
          "the 3D settling column like for like with Phantom (its dustsettle column, grains, "
          "kernel and numerics; half an orbit), npartx 8 and 16, each species' eps_j L1 "
          "against Phantom's own",
      .set = "quick",
      .params = column_params("800"),
      .axes = {axis("n", {"8", "16"})},
      .resolution = "n",
      .resolved_dims = 2,  // n x rows x 24 layers with rows ~ n: N grows as n^2
      .checks = {},
      .profile_fields = {"eps7", "eps9", "eps10", "rho"}};
  // Where ours is above Phantom's (measured): the smallest grains at every npartx (their error
  // sits at the largest grains' fronts, where the backreaction term sum_k eps_k tau_k of their
  // t~_s jumps, and in the top layers), and at npartx 32 the 1.78 mm grains (+12 %).
  const std::array<bool, 10> small = {true, true, true, true, true, true};
  const std::array<bool, 10> at_32 = {true,  true,  true,  true, true,
                                      false, false, false, true, false};
  add_phantom_checks(quick, quick_phantom, {small, small}, 1e-4);
  quick.checks.push_back(list_bound(
      "rho_d_error_of_peak", {1, 2, 3, 4, 5, 6, 7, 8, 9}, 0.05,
      "the paper's Fig. 3 quantity, rho_d,j = eps_j rho, better than a few per cent except the "
      "largest (its text), taken as 5 % of each species' peak: the column's mixture density sits "
      "3-4 % below the reference at its midplane (its relaxed layers and open top) and sets the "
      "small grains' error, 1.8 % at 8 across and 1.4 % at 16; the 5.62 mm grains' (4.5 %, 3.2 %) "
      "is their unresolved cusp (see the order checks)"));
  out.push_back(std::move(quick));

  const std::vector<PhantomErrors> full_phantom = {
      {"8",
       {1.42e-08, 2.58e-08, 4.92e-08, 1.17e-07, 3.92e-07, 1.85e-06, 1.87e-05, 4.37e-05, 1.37e-04,
        4.38e-04}},
      {"16",
       {1.03e-08, 1.93e-08, 4.01e-08, 1.06e-07, 3.92e-07, 1.97e-06, 1.29e-05, 3.08e-05, 8.47e-05,
        2.98e-04}},
      {"32",
       {8.12e-09, 1.54e-08, 3.41e-08, 1.01e-07, 4.17e-07, 2.23e-06, 1.08e-05, 2.59e-05, 5.35e-05,
        2.16e-04}}};
  Study full{.name = "settling-3d-phantom-full",
             .scene = "settling",
             .summary =
                 "settling-3d-phantom at npartx 8, 16, 32 and 48 (191 232 particles), against a "
                 "reference of 1600 cells",
             .set = "full",
             .params = column_params("1600"),
             .axes = {axis("n", {"8", "16", "32", "48"})},
             .resolution = "n",
             .resolved_dims = 2,
             .checks = {},
             .profile_fields = {"eps7", "eps9", "eps10", "rho"}};
  add_phantom_checks(full, full_phantom, {small, small, at_32}, 5e-4);
  out.push_back(std::move(full));
  return out;
}

}  // namespace multigrain::studies::detail
