// The work-precision studies: one method family each (kernels, one-fluid variables, one-fluid
// fluxes), every member at three resolutions, timed in the quiet batch (Study::timed) so that
// the report can name the cheapest member at each accuracy. The two-fluid family (off/linear/mc
// x explicit/implicit) is dustywave-twofluid-reconstruct, timed in the registry.
#include <fmt/format.h>

#include <string>

#include "check_builders.hpp"

namespace multigrain::studies {
namespace detail {

namespace {

Study timed(Study s) {
  s.timed = true;
  return s;
}

const char* kKink =
    "first order: the dust front is a kink (eps' jumps), which every variable smooths over O(h)";
const char* kJump =
    "first order: the settling front is a jump in eps_j, which a scheme of second order where "
    "smooth captures to O(h) in L1";

}  // namespace

std::vector<Study> work_precision_studies() {
  std::vector<Study> out;
  out.push_back(timed(
      {.name = "work-precision-kernels",
       .scene = "soundwave",
       .summary =
           "work against precision of the four kernels at their default hfact: a linear sound wave "
           "in the 3D close-packed slab (8 rows), one period, n = 16 to 64 per wavelength",
       .set = "quick",
       .params = {{"dim", "3"}, {"lattice", "close"}, {"ny", "8"}, {"tmax", "1"}},
       .axes = {axis("kernel", {"cubic", "quintic", "wendland-c2", "wendland-c4"}),
                axis("n", {"16", "32", "64"})},
       .resolution = "n",
       .resolved_dims = 1,  // a slab of fixed rows: N grows as n
       .checks =
           {order("v_g", "L1", 2.0, 0.5,
                  "quintic: second order, the only kernel of the four whose lattice error at its "
                  "default hfact falls below the discretisation error here",
                  {{"kernel", "quintic"}}),
            bound("v_g", "L1", 1.2e-5,
                  "every kernel at 64 per wavelength within 12 % of the amplitude per period: the "
                  "cubic's lattice error at hfact 1.2 (soundwave-3d-close), which no kernel may "
                  "exceed",
                  {{"n", "64"}})},
       .profile_fields = {}}));
  out.push_back(timed(
      {.name = "work-precision-onefluid-variables",
       .scene = "diffusion",
       .summary =
           "work against precision of the one-fluid dust variables (theta, sqrt(eps rho), "
           "sqrt(eps/(1-eps)) with the flux of eq. 41; eps with its own flux): dust diffusion in "
           "3D, t = 1, n = 16 to 32",
       .set = "quick",
       .params = {{"dim", "3"}, {"tmax", "1"}},
       .axes = {axis("variable", {"theta", "sqrt-eps-rho", "sqrt-dtg", "eps"}),
                axis("n", {"16", "24", "32"})},
       .resolution = "n",
       .resolved_dims = 0,
       .checks = {order("eps", "L1", 1.0, 0.2, kKink, {{"variable", "theta"}}),
                  order("eps", "L1", 1.0, 0.2, kKink, {{"variable", "sqrt-eps-rho"}}),
                  order("eps", "L1", 1.0, 0.2, kKink, {{"variable", "sqrt-dtg"}}),
                  one_sided(
                      order("eps", "L1", 1.0, 0.2,
                            "eps: at least first order (the kink); its flux advances the front "
                            "without the lag of eq. 41's geometric mean, so it may converge faster",
                            {{"variable", "eps"}}))},
       .profile_fields = {}}));
  out.push_back(timed(
      {.name = "work-precision-onefluid-fluxes",
       .scene = "settling",
       .summary =
           "work against precision of the eps pair fluxes (capped mean, donor cell, limited donor "
           "cell): the 1D settling column, 3 orbits, n = 100 to 400, the 1 mm grains' eps_10",
       .set = "quick",
       .params = {{"dim", "1"}, {"variable", "eps"}, {"orbits", "3"}, {"outputs", "0"}},
       .axes = {axis("dust-flux", {"mean", "donor", "limited"}), axis("n", {"100", "200", "400"})},
       .resolution = "n",
       .resolved_dims = 0,
       .checks =
           {order("eps10", "L1", 1.0, 0.25, kJump, {{"dust-flux", "mean"}}),
            order("eps10", "L1", 1.0, 0.25, kJump, {{"dust-flux", "limited"}}),
            order("eps10", "L1", 0.5, 0.2,
                  "half order: the donor cell is first order where smooth, and its numerical "
                  "diffusion, ~ v h, smears the jump over sqrt(v h t), so its L1 falls as h^(1/2)",
                  {{"dust-flux", "donor"}})},
       .profile_fields = {}}));
  // Species count at a fixed total dust density (rho_d,j = 1/N, the same t_s): the mixture is
  // the same for every N, so what changes is the cost only.
  std::vector<Variant> counts;
  for (const char* n : {"1", "2", "5", "10", "20"})
    counts.push_back({n, {{"species", n}, {"rhod", fmt::format("{:.17g}", 1.0 / std::stod(n))}}});
  out.push_back(timed(
      {.name = "cost-species",
       .scene = "dustywave",
       .summary =
           "cost against species count: DUSTYWAVE (1D, 400 per wavelength, t = 0.5) with the dust "
           "split into N = 1 to 20 equal species (rho_d,j = 1/N, t_s = 0.01), one-fluid against "
           "two-fluid (a particle set per species)",
       .set = "quick",
       .params = {{"n", "400"}, {"tau", "0.01"}, {"tmax", "0.5"}},
       .axes = {axis("method", {"onefluid", "twofluid"}), Axis{"species", counts}},
       .resolution = "",
       .resolved_dims = 0,
       .checks =
           {only(same_field("v", 1e-7,
                            "one-fluid: equal sub-species obey the one-species equations, so the "
                            "mixture velocity agrees particle by particle whatever N (the time "
                            "integration of the nonlinear dust variable aside)"),
                 {{"method", "onefluid"}}),
            only(same_norm(
                     "v_g", "L1", 0.01,
                     "two-fluid: N equal sets on one lattice exert the one set's drag, relaxed "
                     "species by species (Strang), which splits it by O(dt^2): the gas error "
                     "agrees within 1 %"),
                 {{"method", "twofluid"}}),
            bound("v", "L1", 1e-6, "one-fluid: 1 % of the amplitude at 400 per wavelength",
                  {{"method", "onefluid"}}),
            bound("v_g", "L1", 1e-6, "two-fluid: 1 % of the amplitude at 400 per wavelength",
                  {{"method", "twofluid"}})},
       .profile_fields = {}}));
  return out;
}

}  // namespace detail
}  // namespace multigrain::studies
