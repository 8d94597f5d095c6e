// The studies: each scene's sweeps and the accuracy they promise, with the reason for every
// expectation. Over 400 lines: a table, one entry per study (the families with their own
// builders are in work_precision_studies.cpp, stress_studies.cpp, settling_phantom_studies.cpp);
// the longer record behind each reason is docs/study-reasons.md. Amplitudes: linear waves have A =
// 1e-4 (errors of v in c_s, of rho in rho0), so "1 % of A" is 1e-6.
#include "check_builders.hpp"

namespace multigrain::studies {
namespace {

using namespace detail;

const char* kSmooth = "second order: smooth linear flow, no viscosity, cubic kernel";
const char* kLatticeOffset =
    "the offset removed is the lattice's own SPH density bias, computed independently by a "
    "brute-force lattice sum; what is left (O(A^2) and the h iteration's tolerance) is far below "
    "1 % of A";
const char* kDustBehindJump =
    "one-sided, at least first order: the dust's lag behind a gas jump smeared over O(h) falls "
    "between first and second order while tens of particles resolve the species' zone (1.44 to "
    "1.73 measured)";
const char* kPeriod = "1.4142135623730951";  // one mixture period sqrt(2) L/c_s (rho_d = rho_g)

std::vector<Study> all_studies() {
  std::vector<Study> s;

  // ---- gas ------------------------------------------------------------------------------------
  s.push_back(
      {.name = "soundwave-1d-order2",
       .scene = "soundwave",
       .summary = "linear sound wave in 1D, one period, n = 32 to 256 per wavelength",
       .set = "quick",
       .params = {{"dim", "1"}, {"tmax", "1"}},
       .axes = {axis("n", {"32", "64", "128", "256"})},
       .resolution = "n",
       .resolved_dims = 0,
       .checks = {order("v_g", "L1", 2.0, 0.25, kSmooth), order("rho_g", "L1", 2.0, 0.25, kSmooth),
                  bound("v_g", "L1", 1e-6, "1 % of the amplitude at 256 per wavelength"),
                  lattice_offset("rho_g", 1e-6, kLatticeOffset)},
       .profile_fields = {"v_g", "rho_g"}});
  s.push_back(
      {.name = "soundwave-3d-close",
       .scene = "soundwave",
       .summary =
           "linear sound wave in a 3D close-packed slab (8 rows), cubic and quintic kernels, "
           "n = 16 to 64 per wavelength",
       .set = "quick",
       .params = {{"dim", "3"}, {"lattice", "close"}, {"ny", "8"}, {"tmax", "1"}},
       .axes = {axis("kernel", {"cubic", "quintic"}), axis("n", {"16", "32", "64"})},
       .resolution = "n",
       .resolved_dims = 1,  // a slab of fixed rows: N grows as n, the resolution along x
       .checks = {order("v_g", "L1", 2.0, 0.5,
                        "quintic: second order (measured 1.8 then 1.5 at these resolutions)",
                        {{"kernel", "quintic"}}),
                  bound("v_g", "L1", 1e-6, "quintic: 1 % of the amplitude at 64 per wavelength",
                        {{"kernel", "quintic"}}),
                  bound("rho_g", "L1", 1e-6,
                        "quintic: 1 % of the amplitude at 64 per wavelength; the lattice's own SPH "
                        "density offset (-2e-3, 20 A) is removed and reported, not counted",
                        {{"kernel", "quintic"}}),
                  bound(
                      "v_g", "L1", 1.2e-5,
                      "cubic at hfact 1.2: an error of ~8 % of A per period (bound 12 %) that does "
                      "not shrink "
                      "with n (a lattice error of the kernel at fixed h/dx; grows linearly in t)",
                      {{"kernel", "cubic"}}),
                  lattice_offset("rho_g", 1e-6, kLatticeOffset)},
       .profile_fields = {"v_g", "rho_g"}});
  s.push_back(
      {.name = "sod-order1",
       .scene = "sod",
       .summary = "Sod shock tube, 1D, t = 0.2, n = 200 to 800 in the left state",
       .set = "quick",
       .params = {},
       .axes = {axis("n", {"200", "400", "800"})},
       .resolution = "n",
       .resolved_dims = 0,
       .checks = {order("rho_g", "L1", 1.0, 0.35,
                        "first order: discontinuities (shock, contact) dominate the L1 error"),
                  bound("rho_g", "L1", 8e-3,
                        "within 0.8 % of rho_L on average over |x| < 0.5 at 400 (the standard "
                        "resolution of the test)",
                        {{"n", "400"}}),
                  conserved("energy", 1e-4, "the leapfrog conserves energy to O(dt^2)"),
                  list_bound(
                      "shock_tv_excess", {}, 0.3,
                      "the artificial viscosity damps the post-shock ringing: the velocity's total "
                      "variation beyond the exact profile's, in plateau velocities, stays near 0.1 "
                      "(0.118, 0.121, 0.090 measured at 200, 400, 800)"),
                  list_bound("shock_overshoot", {}, 0.03,
                             "the velocity rises at most 3 % above the exact plateau (1.4, 0.97, "
                             "0.69 % measured at 200, 400, 800; 6.8 % with a quarter of the "
                             "viscosity)")},
       .profile_fields = {"rho_g", "v_g", "u_g"}});
  s.push_back(
      {.name = "settling-gas-equilibrium-3d",
       .scene = "settling-gas",
       .summary = "hydrostatic isothermal column in vertical gravity, 3D, 10 orbits",
       .set = "quick",
       .params = {{"dim", "3"}, {"orbits", "10"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound("v_g", "Linf", 0.01,
                        "equilibrium: no particle within 1.5 H drifts faster than 1 % of c_s"),
                  bound("rho_g", "L1", 0.01,
                        "equilibrium: the density within 1.5 H stays within 1 % of the Gaussian")},
       .profile_fields = {"rho_g", "v_g"}});
  s.push_back(
      {.name = "settling-gas-equilibrium-1d",
       .scene = "settling-gas",
       .summary =
           "hydrostatic isothermal column in vertical gravity, 1D (200 particles), 10 orbits",
       .set = "quick",
       .params = {{"dim", "1"}, {"n", "200"}, {"orbits", "10"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound("v_g", "Linf", 0.01,
                        "equilibrium: no particle within 1.5 H drifts faster than 1 % of c_s"),
                  bound("rho_g", "L1", 0.01,
                        "equilibrium: the density within 1.5 H stays within 1 % of the Gaussian")},
       .profile_fields = {"rho_g", "v_g"}});

  // ---- one-fluid dust diffusion -----------------------------------------------------------------
  s.push_back(
      {.name = "diffusion-1d",
       .scene = "diffusion",
       .summary =
           "one-fluid dust diffusion (Barenblatt), 1D, fixed particles, t = 1, n = 50 to 400",
       .set = "quick",
       .params = {{"dim", "1"}, {"tmax", "1"}},
       .axes = {axis("n", {"50", "100", "200", "400"})},
       .resolution = "n",
       .resolved_dims = 0,
       // No order check: in 1D the error stalls near 1e-4 from n = 200 (the 1D operator's
       // lattice second moment is ~1.02 at hfact 1.2, a bias that does not shrink with n;
       // the MULTIGRAIN issue removes it), so only the level is promised.
       .checks = {bound("eps", "L1", 2e-4, "0.2 % of eps0 on average at 400 particles"),
                  conserved("dust_mass", 1e-5,
                            "theta = asin sqrt(eps) is evolved, not eps: the dust mass is kept to "
                            "the time-integration error (1.5e-6 measured)")},
       .profile_fields = {"eps"}});
  s.push_back(
      {.name = "diffusion-3d-phantom",
       .scene = "diffusion",
       .summary =
           "one-fluid dust diffusion, 3D, Phantom's test: 32^3 particles in a unit box, t = 10",
       .set = "quick",
       .params = {{"dim", "3"}, {"n", "32"}, {"L", "1"}, {"tmax", "10"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {tight(
                      bound("eps_support", "L2", 6.39e-4 * 1.1,
                            "within 10 % of Phantom's 6.39e-4 in Phantom's norm (rms over the "
                            "particles where the exact eps > 0; docs/peers.md)"),
                      "the bound is Phantom's own error plus 10 %, a comparison and not an error "
                      "model: theta with the geometric-mean flux (41) is 5.7 % worse than Phantom "
                      "here (6.76e-4 measured)"),
                  conserved("dust_mass", 1e-5,
                            "theta = asin sqrt(eps) is evolved, not eps: the dust mass is kept to "
                            "the time-integration error")},
       .profile_fields = {"eps"},
       .resolution_inverted = false,
       .profile_where = {},
       .peers = {
           {"Phantom", "eps_support", "L2", 6.39e-4,
            "Phantom's dustydiffuse test at t = 10 in its norm (rms where the exact eps > 0); "
            "docs/peers.md"}}});
  s.push_back(
      {.name = "diffusion-3d-phantom-eps",
       .scene = "diffusion",
       .summary = "one-fluid dust diffusion, 3D, Phantom's test (32^3, unit box, t = 10), evolving "
                  "eps itself with the arithmetic-mean pair flux (--variable eps)",
       .set = "quick",
       .params = {{"dim", "3"}, {"n", "32"}, {"L", "1"}, {"tmax", "10"}, {"variable", "eps"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound("eps_support", "L2", 3.2e-4,
                        "half Phantom's 6.39e-4 in its norm (the MULTIGRAIN issue's target; "
                        "1.57e-4 measured, theta's geometric-mean flux 6.76e-4): the front no "
                        "longer lags, since an empty particle gains eps at once"),
                  conserved("dust_mass", 1e-12,
                            "eps is evolved itself and its positivity bound keeps it >= 0 with no "
                            "floor: the dust mass is kept to round-off (1.5e-14 measured)")},
       .profile_fields = {"eps"},
       .resolution_inverted = false,
       .profile_where = {},
       .peers = {
           {"Phantom", "eps_support", "L2", 6.39e-4,
            "Phantom's dustydiffuse test at t = 10 in its norm (rms where the exact eps > 0); "
            "docs/peers.md"}}});
  s.push_back(
      {.name = "diffusion-3d-order",
       .scene = "diffusion",
       .summary = "one-fluid dust diffusion, 3D, t = 1, n = 16 to 32",
       .set = "quick",
       .params = {{"dim", "3"}, {"tmax", "1"}},
       .axes = {axis("n", {"16", "24", "32"})},
       .resolution = "n",
       .resolved_dims = 0,
       .checks = {order("eps", "L1", 1.0, 0.2,
                        "first order: the front of eps is a kink (eps' jumps) and r_c spans only 3 "
                        "to 6 spacings here")},
       .profile_fields = {"eps"}});
  {
    Axis split{"species", {{"1", {{"species", "1"}}}, {"10", {{"species", "10"}}}}};
    s.push_back({.name = "diffusion-equal-split",
                 .scene = "diffusion",
                 .summary = "the paper's Fig. 1: ten equal sub-species diffuse as one (1D, t = 1)",
                 .set = "quick",
                 .params = {{"dim", "1"}, {"n", "200"}, {"tmax", "1"}},
                 .axes = {split},
                 .resolution = "",
                 .resolved_dims = 0,
                 .checks = {same_field(
                     "eps", 1e-6,
                     "equal sub-species with one t_s obey the equation of their sum (Hutchison, "
                     "Price & Laibe 2018, §2.4; docs/physics.md), so the runs differ only by the "
                     "time integration of theta_j = asin sqrt(eps_j), about either run's dust-mass "
                     "drift (1.5e-6, diffusion-1d; 1.7e-8 measured)")},
                 .profile_fields = {"eps"}});
  }

  // ---- two-fluid dust ---------------------------------------------------------------------------
  s.push_back(
      {.name = "dustybox-phantom",
       .scene = "dustybox",
       .summary = "two-fluid DUSTYBOX, Phantom's case (3D, 24^3 gas + 24^3 dust, K = 0.35, t = 1)",
       .set = "quick",
       .params = {{"dim", "3"}, {"outputs", "20"}},
       .axes = {axis("drag", {"explicit", "implicit"})},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound("v_g", "Linf", 1e-3, "dv = exp(-2Kt) to 0.1 % at the gas time step"),
                  bound("v_d", "Linf", 1e-3, "as v_g"),
                  conserved("momentum", 1e-12, "pairwise drag: momentum exchanged exactly")},
       .profile_fields =
           {}});  // no profile: the box is uniform; the report draws dv(t) from "outputs"
  s.push_back(
      {.name = "dustybox-three-phase",
       .scene = "dustybox",
       .summary =
           "two-fluid DUSTYBOX with three phases, K = 0.1, 1, 10 (1D, 64 per side, Phantom's "
           "quintic kernel), explicit and implicit drag",
       .set = "quick",
       .params = {{"dim", "1"},
                  {"n", "64"},
                  {"kernel", "quintic"},
                  {"K", "0.1,1,10"},
                  {"rhod", "1,1,1"},
                  {"vd", "1,0.5,-1"}},
       .axes = {axis("drag", {"explicit", "implicit"})},
       .resolution = "",
       .resolved_dims = 0,
       .checks =
           {bound("v_g", "Linf", 1e-4,
                  "the phases relax in turn (Strang), second order in dt: 1e-4 at the gas step"),
            bound("v_d1", "Linf", 1e-4, "as v_g"), bound("v_d2", "Linf", 1e-4, "as v_g"),
            bound("v_d3", "Linf", 1e-4, "as v_g"),
            conserved("momentum", 1e-12, "pairwise drag: momentum exchanged exactly")},
       .profile_fields = {}});
  s.push_back(
      {.name = "dustybox-three-phase-dt-order2",
       .scene = "dustybox",
       .summary = "three-phase DUSTYBOX (K = 0.1, 1, 10; 1D, 64, quintic), implicit drag, Courant "
                  "factor 0.4 to 0.1: the drag update's order in dt",
       .set = "quick",
       .params = {{"dim", "1"},
                  {"n", "64"},
                  {"kernel", "quintic"},
                  {"K", "0.1,1,10"},
                  {"rhod", "1,1,1"},
                  {"vd", "1,0.5,-1"},
                  {"drag", "implicit"},
                  {"core-skin", "0"}},
       .axes = {axis("ccour", {"0.4", "0.2", "0.1"})},
       .resolution = "ccour",
       .resolved_dims = 0,
       .checks = {order("v_d1", "Linf", 2.0, 0.2,
                        "second order in dt: the phases relax in turn, in reverse order after the "
                        "kick (a symmetric product)"),
                  order("v_d3", "Linf", 2.0, 0.2, "as v_d1, for the stiffest phase (K = 10)")},
       .profile_fields = {},
       .resolution_inverted = true});
  {
    Axis law{"law",
             {{"K", {{"K", "1"}, {"tmax", "0.5"}}},
              {"tau", {{"tau", "0.5"}, {"tmax", "0.25"}}},
              {"ts", {{"ts", "0.25"}, {"tmax", "0.25"}}},
              {"epstein", {{"sizes", "0.25"}, {"supersonic", "0"}, {"tmax", "0.25"}}},
              {"epstein-kwok", {{"sizes", "0.25"}, {"supersonic", "1"}, {"tmax", "0.25"}}}}};
    s.push_back(
        {.name = "dustybox-drag-laws",
         .scene = "dustybox",
         .summary =
             "two-fluid DUSTYBOX (1D, 32 per side, implicit drag, dust at Mach 1) under every "
             "drag law: K, tau, t_s, Epstein, Epstein with Kwok's supersonic correction, each "
             "to about one e-folding of its relaxation (where the velocities depend most on "
             "the rate)",
         .set = "quick",
         .params = {{"dim", "1"}, {"n", "32"}},
         .axes = {law},
         .resolution = "",
         .resolved_dims = 0,
         .checks = {bound("v_g", "Linf", 2e-3,
                          "each law's relaxation against its exact solution (exp(Mt), or Kwok's "
                          "closed form) to 0.2 % of the initial velocity difference, above the "
                          "implicit drag's O((rate dt)^2) error (6.2e-4 measured at K = 1)"),
                    bound("v_d", "Linf", 2e-3, "as v_g"),
                    conserved("momentum", 1e-12, "pairwise drag: momentum exchanged exactly")},
         .profile_fields = {}});
  }
  s.push_back(
      {.name = "dustywave-twofluid-reconstruct",
       .scene = "dustywave",
       .summary = "the paper's Fig. 4: two-fluid DUSTYWAVE at K = 1000 (1D), one mixture period, "
                  "velocity reconstruction off/linear/mc, explicit and implicit drag",
       .set = "quick",
       .params = {{"tmax", kPeriod}},
       .axes = {axis("drag", {"explicit", "implicit"}),
                axis("reconstruct", {"off", "linear", "mc"}),
                axis("n", {"25", "50", "100", "200", "400"})},
       .resolution = "n",
       .resolved_dims = 0,
       .checks = {bound("v_g", "L1", 2e-6, "mc: within 2 % of the amplitude at 100 per wavelength",
                        {{"reconstruct", "mc"}, {"n", "100"}}),
                  at_least("v_g", "L1", 3e-5,
                           "over-damping reproduced: without reconstruction the drag damps the "
                           "wave (most of the amplitude lost at 100 per wavelength; the paper: "
                           "~1e4 particles needed)",
                           {{"reconstruct", "off"}, {"drag", "explicit"}, {"n", "100"}}),
                  fitted_from(
                      order("v_g", "L1", 2.0, 0.25,
                            "mc: second order once resolved (a smooth wave, whose extrema the "
                            "limiter leaves second order in L1), fitted from 50 per wavelength "
                            "because at 25 the explicit wave is still over-damped",
                            {{"reconstruct", "mc"}}),
                      50)},
       .profile_fields = {"v_g", "rho_d"},
       .resolution_inverted = false,
       .profile_where = {{"n", "100"}},
       .timed = true});  // the two-fluid family's work against precision
  s.push_back(
      {.name = "dustywave-twofluid-drag-strength",
       .scene = "dustywave",
       .summary = "two-fluid DUSTYWAVE (1D, 100 per wavelength, mc) at K = 1, 10, 100, one mixture "
                  "period: the drag strength itself (at K = 1000 the coupled wave hardly depends "
                  "on K)",
       .set = "quick",
       .params = {{"n", "100"}, {"tmax", kPeriod}},
       .axes = {axis("K", {"1", "10", "100"})},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound("v_g", "L1", 2e-6, "2 % of the amplitude at 100 per wavelength, each K"),
                  bound("v_d", "L1", 2e-6, "as v_g"),
                  bound("rho_d", "L1", 2e-6, "as v_g, for the dust density perturbation"),
                  lattice_offset("rho_g", 1e-6, kLatticeOffset),
                  lattice_offset("rho_d", 1e-6, kLatticeOffset)},
       .profile_fields = {"v_g", "v_d"}});
  s.push_back(
      {.name = "dustywave-twofluid-phantom-fixture",
       .scene = "dustywave",
       .summary = "two-fluid DUSTYWAVE as Phantom's test dump (3D, 24 x 12 x 12 close-packed, "
                  "co-located dust, adiabatic, K = 1000), to t = 0.1",
       .set = "quick",
       .params = {{"dim", "3"},
                  {"n", "24"},
                  {"ny", "12"},
                  {"eos", "adiabatic"},
                  {"offset", "0"},
                  {"tmax", "0.1"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound(
                      "v_g", "L1", 1e-6,
                      "1 % of the amplitude: the mc reconstruction removes the over-damping at 24 "
                      "per wavelength"),
                  conserved("momentum", 1e-12, "pairwise drag and forces")},
       .profile_fields = {"v_g"},
       .resolution_inverted = false,
       .profile_where = {},
       .peers = {{"Phantom", "v_g", "L1", 6.743e-6,
                  "Phantom's own dump of this case (verification/fixtures/phantom), read by "
                  "multigrain check"}}});
  s.push_back(
      {.name = "dustywave-onefluid-tva",
       .scene = "dustywave",
       .summary =
           "one-fluid (MULTIGRAIN) DUSTYWAVE against the two-fluid exact solution: the TVA's "
           "error shrinks with t_s (K = 10 to 100, n = 200)",
       .set = "quick",
       .params = {{"method", "onefluid"}, {"n", "200"}},
       .axes = {axis("K", {"10", "30", "100"})},
       .resolution = "K",
       .resolved_dims = 0,
       .checks =
           {one_sided(order(
                "v", "L1", 1.0, 0.3,
                "the terminal-velocity approximation is first order in t_s (Laibe & Price 2014; "
                "Price & Laibe 2015), so its error falls at least as t_s ~ 1/K, judged on the "
                "lower edge as this wave's falls faster (1.56 fitted)")),
            bound("v", "L1", 2e-7,
                  "0.2 % of the amplitude at K = 100 (t_s = 0.005; 0.1 % measured): the TVA "
                  "and the SPH dust-diffusion rate together"),
            conserved("dust_mass", 1e-10, "the dust update is conservative")},
       .profile_fields = {"v", "rho_d"}});
  {
    Axis split{"species",
               {{"1", {{"species", "1"}, {"rhod", "1"}, {"tau", "0.001"}}},
                {"10", {{"species", "10"}, {"rhod", "0.1"}, {"tau", "0.001"}}}}};
    s.push_back(
        {.name = "dustywave-onefluid-equal-split",
         .scene = "dustywave",
         .summary =
             "the paper's Fig. 1: ten equal sub-species (same grains) of one-fluid DUSTYWAVE "
             "move as one",
         .set = "quick",
         .params = {{"method", "onefluid"}, {"n", "100"}},
         .axes = {split},
         .resolution = "",
         .resolved_dims = 0,
         .checks = {same_field("v", 1e-7,
                               "equal sub-species obey the one-species equations, so the mixture "
                               "velocity agrees particle by particle up to the time integration of "
                               "the nonlinear dust variable, which differs with eps_j (1.2e-9 of "
                               "max |v| measured)"),
                    same_field("rho_g", 1e-7, "as v (5.7e-14 measured)")},
         .profile_fields = {"v"}});
  }
  s.push_back(
      {.name = "dustyshock-onefluid-equal-split",
       .scene = "dustyshock",
       .summary = "the paper's Fig. 1, the shock: one-fluid DUSTYSHOCK (dust-to-gas ratio 1, K = "
                  "1000) with the dust as one species or as ten equal sub-species (same grains, "
                  "K_j = K/10, dtg shared) moves as one",
       .set = "quick",
       .params = {{"method", "onefluid"}},
       .axes = {axis("species", {"1", "10"})},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {same_field("v", 1e-5,
                             "equal sub-species obey the one-species equations, so the velocity "
                             "agrees particle by particle up to the time integration of the "
                             "nonlinear dust variable theta_j, which differs with eps_j (2e-8 of "
                             "its maximum measured)"),
                  same_field("rho_g", 1e-5,
                             "as v: (1 - sum eps_j) rho, the ten sin^2 theta_j summed against one "
                             "(1.2e-6 measured)"),
                  same_field("rho_d", 1e-5,
                             "as rho_g, the ten species' dust density summed (1.3e-6 measured)")},
       .profile_fields = {"v", "rho_g", "rho_d"}});
  s.push_back(
      {.name = "dustywave-onefluid-adiabatic",
       .scene = "dustywave",
       .summary = "adiabatic one-fluid DUSTYWAVE (gamma 5/3, K = 100, 200 per wavelength): the gas "
                  "carrying its enthalpy, or its internal energy alone (Price & Laibe 2015, as "
                  "Phantom), as it moves against the dust",
       .set = "quick",
       .params = {{"method", "onefluid"}, {"eos", "adiabatic"}, {"K", "100"}, {"n", "200"}},
       .axes = {axis("dust-energy-flux", {"enthalpy", "energy"})},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound(
                      "v", "L1", 2e-7,
                      "enthalpy: within 0.2 % of A of the exact adiabatic wave (0.06 % "
                      "measured; the internal-energy form: 1.7 %, an error of first order in t_s)",
                      {{"dust-energy-flux", "enthalpy"}}),
                  bound("rho_g", "L1", 2e-7, "as v (0.11 % measured)",
                        {{"dust-energy-flux", "enthalpy"}}),
                  conserved("energy", 1e-10, "the dust term of du~/dt is a pairwise flux")},
       .profile_fields = {"v", "rho_g"}});
  s.push_back(
      {.name = "dustyshock-onefluid",
       .scene = "dustyshock",
       .summary = "one-fluid DUSTYSHOCK (dust-to-gas ratio 1, K = 1000, adiabatic) against the "
                  "perfect-coupling shock, with and without the gas fraction in the viscosity",
       .set = "quick",
       .params = {{"method", "onefluid"}},
       .axes = {axis("visc-eps-factor", {"off", "on"})},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound("v", "L1", 0.02,
                        "within 2 % (L1 over |x| < 0.5, velocities of order 1; 0.63 % off, 0.51 % "
                        "on measured)"),
                  bound("rho_g", "L1", 0.02, "as v (0.59 % and 0.56 %)"),
                  bound("rho_d", "L1", 0.02, "as v (0.58 % and 0.55 %)"),
                  conserved("energy", 1e-4, "time integration (1.5e-5 measured)")},
       .profile_fields = {"v", "rho_g", "rho_d"}});
  s.push_back(
      {.name = "settling-1d",
       .scene = "settling",
       .summary =
           "the paper's Figs. 2-3: ten grain sizes (0.1 µm to 1 mm) settling in a disc column "
           "at 50 au, 1D, 400 particles, 15 orbits, one-fluid, Epstein drag, the paper's theta and "
           "flux (41)",
       .set = "quick",
       .params = {{"n", "400"}, {"variable", "theta"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks =
           {tight(
                list_bound("front_rel_error", {7, 8, 9}, 0.01,
                           "the 46 µm, 130 µm and 360 µm fronts within 1 % of the distance fallen "
                           "(+0.97, +0.48 and +0.26 % measured), a front being where eps_j falls "
                           "to half the reference's value behind it"),
                "1 % of the fall is the paper's claimed accuracy for a front that has fallen many "
                "particle spacings (46 µm has fallen ~30 here), not an error model of this run, "
                "and theta with flux (41) just meets it (0.97 % measured)"),
            list_bound("front_rel_error", {6}, 0.03,
                       "17 µm: within 3 % (+1.54 % measured); it has fallen only 0.8 H, a few "
                       "particle spacings of the thin top (the fronts of the grains below 10 µm "
                       "have not yet left the top particle)"),
            list_bound(
                "front_rel_error", {10}, 0.01,
                "the largest grains (the paper: better than a few per cent except the largest): "
                "+0.12 % measured with the TVA cap, the 1D default (--dust-flux-limit auto)"),
            known_failure(
                fronts("every resolved front at every output by the settling criterion (1 % of the "
                       "fall once fallen 15 spacings, else 0.6 spacing), which theta with flux "
                       "(41) at 400 particles misses (46 µm 1.55 % off at 9 orbits)"),
                "issue 32: settling as accurate as it is fast"),
            profiles(
                0.02,
                "the profile error of each species at every output, L1 over the column in units "
                "of the reference's peak eps_j: first order in the spacing (0.9 % at 400 "
                "particles, 0.4 % at 800, for the worst species), so 2 % at 400"),
            list_bound(
                "rho_d_error_of_peak", {}, 0.02,
                "the paper's Fig. 3 quantity, rho_d,j = eps_j rho, in units of its reference "
                "peak: the eps_j profile bound (2 %), the mixture density adding its own "
                "error (L1 0.15 % of the midplane density)"),
            conserved("dust_mass", 1e-8,
                      "theta is evolved, not eps: each species' mass kept to the time "
                      "integration error")},
       .profile_fields = {"eps1", "eps2", "eps3", "eps4", "eps5", "eps6", "eps7", "eps8", "eps9",
                          "eps10", "rho"}});
  s.push_back(
      {.name = "settling-1d-limited",
       .scene = "settling",
       .summary =
           "settling-1d with the scene's default dust variable and flux, eps_j with the limited "
           "donor cell (--variable eps --dust-flux limited)",
       .set = "quick",
       .params = {{"n", "400"}, {"variable", "eps"}, {"dust-flux", "limited"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks =
           {list_bound(
                "front_rel_error", {7, 8, 9}, 0.01,
                "the 46 µm, 130 µm and 360 µm fronts within 1 % of the distance fallen "
                "(+0.28, +0.07 and +0.02 % measured; at 800 particles +0.14, +0.03, +0.01 %)"),
            list_bound("front_rel_error", {6}, 0.03,
                       "17 µm: within 3 % (+0.90 % measured at 400, +0.64 % at 800: a front a few "
                       "particle spacings below the thin top)"),
            list_bound("front_rel_error", {10}, 0.01,
                       "the largest grains: +0.03 % measured with the TVA cap (the 1D default; "
                       "+1.75 % with the dust-flux limiter)"),
            list_bound("front_error_spacings", {5, 6, 7, 8, 9}, 0.5,
                       "every resolved front but the largest's within half a particle spacing "
                       "(m/rho at the reference front) of the reference's (6 µm 0.42, 17 µm 0.10, "
                       "46 µm 0.09 measured)"),
            fronts(
                "every resolved front at every output by the settling criterion (1 % of the fall "
                "once fallen 15 spacings, else 0.6 spacing): 0.90 of it used, by 6 µm at 9 orbits, "
                "fallen 2.5 spacings (0.54 spacing)"),
            profiles(
                0.02,
                "the profile error of each species at every output, L1 over the column in units "
                "of the reference's peak eps_j: first order in the spacing (0.8 % at 400 "
                "particles, 0.4 % at 800), so 2 % at 400"),
            conserved("dust_mass", 1e-12,
                      "eps_j is evolved itself and the pair flux is antisymmetric: each species' "
                      "dust mass kept to round-off")},
       .profile_fields = {"eps1", "eps2", "eps3", "eps4", "eps5", "eps6", "eps7", "eps8", "eps9",
                          "eps10", "rho"}});
  s.push_back(
      {.name = "settling-1d-800",
       .scene = "settling",
       .summary = "settling-1d-limited at twice the resolution, 800 particles: every front from 17 "
                  "µm to 1 "
                  "mm within 1 % of the distance fallen",
       .set = "quick",
       .params = {{"n", "800"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks =
           {list_bound("front_rel_error", {6, 7, 8, 9, 10}, 0.01,
                       "17 µm to 1 mm within 1 % (+0.64, +0.14, +0.03, +0.01 and +0.01 % "
                       "measured), as each has fallen some 25 spacings, enough for a front read to "
                       "about a fifth of a spacing"),
            list_bound(
                "front_rel_error", {5}, 0.05,
                "6 µm, fallen 0.5 H, 7 spacings of the thin column there: within 5 % (+2.73 % "
                "measured, +0.14 % at 3200 particles; with the dust on whole particles +3.39, "
                "+1.59 and +0.69 % at 800, 1600 and 3200)"),
            list_bound("front_error_spacings", {5, 6, 7, 8, 9}, 0.3,
                       "6 µm to 360 µm within 0.3 of the local particle spacing (0.21, 0.15, 0.09, "
                       "0.05, 0.03 measured, fallen 7.5, 23, 66, 172, 386 spacings; at 1600 "
                       "particles 2 µm, now resolved, 0.21, fallen 4.4)"),
            fronts(
                "every resolved front at every output by the settling criterion: 0.82 of it used, "
                "by 46 µm at 6 orbits, fallen 26 spacings (0.82 % of its fall)"),
            profiles(
                0.01,
                "the profile error of each species at every output, L1 over the column in units "
                "of the reference's peak eps_j: first order in the spacing (0.9 % at 400 "
                "particles, 0.4 % at 800), so 1 % at 800"),
            conserved("dust_mass", 1e-12, "each species' dust mass kept to round-off")},
       .profile_fields = {"eps1", "eps2", "eps3", "eps4", "eps5", "eps6", "eps7", "eps8", "eps9",
                          "eps10", "rho"}});
  s.push_back(
      {.name = "settling-3d",
       .scene = "settling",
       .summary =
           "the paper's Figs. 2-3 in 3D: ten grain sizes settling in a periodic 0.5 H x 0.5 H "
           "column (2554 particles, 8 across at the midplane, dust to 2.99 H and gas to 4 H, the "
           "column relaxed for an orbit with its dust frozen), 15 orbits, dust-flux limiter on, "
           "the "
           "paper's theta and flux (41)",
       .set = "quick",
       .params = {{"dim", "3"}, {"n", "8"}, {"variable", "theta"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks =
           {list_bound(
                "front_rel_error", {7, 8, 9, 10}, 0.05,
                "the 46 µm to 1 mm fronts (on the laterally averaged profile) within 5 % of the "
                "distance fallen at this coarse resolution (+1.61, +0.97, -0.04 and +1.49 % "
                "measured against the mixture-balanced reference)"),
            known_failure(
                fronts(
                    "every resolved front at every output by the settling criterion: theta at 8 "
                    "across misses it, the 1 mm front 1.28 % off at 12 orbits, fallen 35 spacings"),
                "issue 32: settling as accurate as it is fast"),
            known_failure(
                profiles(
                    0.05,
                    "the profile error of each species at every output in units of the reference's "
                    "peak eps_j: 5 % is the 1D error's first-order convergence (0.9 % at 400 "
                    "particles) carried to this column's midplane spacing, about six times "
                    "coarser"),
                "issue 32: settling as accurate as it is fast"),
            conserved("dust_mass", 1e-5,
                      "each species' dust mass kept to the time integration error (1.3e-6 measured "
                      "for the largest grains)")},
       .profile_fields = {"eps1", "eps2", "eps3", "eps4", "eps5", "eps6", "eps7", "eps8", "eps9",
                          "eps10", "rho"}});
  s.push_back(
      {.name = "settling-3d-limited",
       .scene = "settling",
       .summary =
           "the paper's Figs. 2-3 in 3D as settling-3d, eps_j evolved with the limited donor-cell "
           "flux (--variable eps --dust-flux limited): the dust of one height stays even, the "
           "fronts sharp",
       .set = "quick",
       .params = {{"dim", "3"}, {"n", "8"}, {"variable", "eps"}, {"dust-flux", "limited"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks =
           {list_bound(
                "front_rel_error", {7, 8, 9}, 0.01,
                "the 46 µm, 130 µm and 360 µm fronts within 1 % of the distance fallen, already at "
                "8 across (+0.70, +0.20 and -0.45 % measured)"),
            list_bound("front_rel_error", {10}, 0.05,
                       "the largest grains, TVA invalid above ~2 H (+0.37 % measured)"),
            list_bound(
                "front_error_spacings", {4, 5, 6, 7, 8, 9}, 0.5,
                "every resolved front but the largest's within half the local particle spacing "
                "((m/rho)^(1/3) at the reference front) of the reference's, as a front fallen "
                "under ~15 spacings is judged in spacings (2 µm 0.36 measured)"),
            fronts(
                "every resolved front at every output by the settling criterion: 0.61 of it used, "
                "by 2 µm at 12 orbits, fallen 1.1 spacings"),
            known_failure(
                profiles(
                    0.05,
                    "the profile error of each species at every output in units of the reference's "
                    "peak eps_j: 5 % is the 1D error's first-order convergence (0.9 % at 400 "
                    "particles) carried to this column's midplane spacing, about six times "
                    "coarser"),
                "issue 32: settling as accurate as it is fast"),
            known_failure(
                list_bound(
                    "rho_d_error_of_peak", {1, 2, 3, 4, 5, 6, 7, 8, 9}, 0.05,
                    "the paper's Fig. 3 quantity, rho_d,j = eps_j rho, better than a few per cent "
                    "except the largest (its text), as 5 % of each species' peak"),
                "issue 32: settling as accurate as it is fast"),
            conserved("dust_mass", 1e-12,
                      "eps_j is evolved itself and the pair flux is antisymmetric: each species' "
                      "dust mass kept to round-off (6e-14 measured)")},
       .profile_fields = {"eps1", "eps2", "eps3", "eps4", "eps5", "eps6", "eps7", "eps8", "eps9",
                          "eps10", "rho"}});
  s.push_back(
      {.name = "dustyshock-twofluid",
       .scene = "dustyshock",
       .summary = "the paper's Fig. 5: two-fluid DUSTYSHOCK, dust-to-gas ratio 1, K = 1000, "
                  "velocity reconstruction off, linear and mc, against the perfect-coupling shock",
       .set = "quick",
       .params = {},
       .axes = {axis("reconstruct", {"off", "linear", "mc"})},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {bound("v_g", "L1", 0.03,
                        "mc: within a few per cent of the perfect-coupling shock (L1 over |x| < "
                        "0.5, velocities of order 1; 1.29 % measured, linear 1.43 %, off 3.08 %)",
                        {{"reconstruct", "mc"}}),
                  bound("v_d", "L1", 0.03, "as v_g", {{"reconstruct", "mc"}}),
                  list_bound("shock_tv_excess", {}, 0.3,
                             "mc: the limiter removes most of the oscillation unlimited "
                             "reconstruction makes behind the shock (the paper's Fig. 5), so the "
                             "bound sits between mc's excess variation (0.18 and 0.17 measured) "
                             "and linear's (0.47)",
                             {{"reconstruct", "mc"}}),
                  list_at_least("shock_tv_excess", {}, 0.3,
                                "linear: the oscillations reproduced (0.47 and 0.47 measured), so "
                                "the check above can tell a limiter from none",
                                {{"reconstruct", "linear"}}),
                  list_bound("shock_overshoot", {}, 0.1,
                             "mc: velocities at most 10 % above the exact plateau (6.9 % measured "
                             "for gas and dust), an overshoot that is the method's, from the sign "
                             "flips of u* against u that the reconstruction needs in smooth flow",
                             {{"reconstruct", "mc"}})},
       .profile_fields = {"v_g", "v_d", "rho_g"}});
  // The steady finite-drag shock: the analytic library's dustyshock-drag judging a simulation.
  // Error model of the jump (first order): the gas velocity jump dv = v0 - v1 = 0.83 is spread
  // over at most 10 particles (support 2h either side, h = 1.2 spacings) among the ~100 in the
  // window at n = 96, each off by dv/4 on average: L1(v_g) <= 10 (0.83/4)/100 = 0.021. The dust
  // velocity is continuous; what it feels is the gas too fast over the ~2h behind the measured
  // jump, by ~dv/2: it lags by (dv/2)(2h/l_j), which relaxes over its own zone l_j, so L1(v_d,j)
  // ~ (dv/2) 2h/W = 0.01 over a window W = 0.47 (h = 5.6e-3 behind the jump at n = 96). Mass
  // fluxes J = rho v are constant: rho errors are rho/v times the velocity's (rho_g/v_g ~ 5
  // behind the jump, rho_d/v_d ~ 0.6).
  s.push_back(
      {.name = "dustyshock-steady",
       .scene = "dustyshock-steady",
       .summary =
           "the steady J-shock of Benitez-Llambay et al. 2019 with two dust species (K = 2.5 "
           "and 5, dust-to-gas 0.125 each, Mach 1.5), grown from colliding streams, against "
           "the finite-drag structure of dustyshock-drag; n = 24, 48, 96 (26 to 100 "
           "particles across the slower species' relaxation zone)",
       .set = "quick",
       .params = {},
       .axes = {axis("n", {"24", "48", "96"})},
       .resolution = "n",
       .resolved_dims = 0,
       .checks = {order("v_g", "L1", 1.0, 0.25,
                        "first order: the gas jump is captured over a few smoothing lengths "
                        "(0.99 measured)"),
                  order("rho_g", "L1", 1.0, 0.25, "as v_g (1.11 measured)"),
                  bound("v_g", "L1", 0.021,
                        "the jump smeared over <= 10 of the window's ~100 particles (the error "
                        "model above the study; 0.0124 measured)"),
                  bound("rho_g", "L1", 0.1, "rho_g/v_g ~ 5 times v_g's bound (0.028 measured)"),
                  one_sided(order("v_d1", "L1", 1.0, 0.25, kDustBehindJump)),
                  one_sided(order("v_d2", "L1", 1.0, 0.25, kDustBehindJump)),
                  one_sided(order("rho_d1", "L1", 1.0, 0.25, kDustBehindJump)),
                  one_sided(order("rho_d2", "L1", 1.0, 0.25, kDustBehindJump)),
                  bound("v_d1", "L1", 0.01,
                        "the lag behind a jump smeared over 2h, relaxed over the window (model "
                        "above; 3.6e-3 measured)"),
                  bound("v_d2", "L1", 0.01, "as v_d1 (4.4e-3 measured)"),
                  bound("rho_d1", "L1", 0.006,
                        "rho_d/v_d ~ 0.6 times v_d's bound (6.3e-4 measured)"),
                  bound("rho_d2", "L1", 0.006, "as rho_d1 (1.1e-3 measured)")},
       .profile_fields = {"v_g", "v_d1", "v_d2", "rho_d1"}});
  s.push_back({.name = "thread-invariance",
               .scene = "dustywave",
               .summary = "two-fluid 3D DUSTYWAVE slab, 1 and 2 threads: the same bits",
               .set = "quick",
               .params = {{"dim", "3"}, {"n", "32"}, {"ny", "6"}, {"tmax", "0.1"}},
               .axes = {axis("threads", {"1", "2"})},
               .resolution = "",
               .resolved_dims = 0,
               .checks = {same_norm(
                   "", "", 0.0,
                   "every pair sum is a per-particle gather in a fixed neighbour order: the final "
                   "states (every particle array), errors and conservation bit for bit")},
               .profile_fields = {}});

  // ---- full set (label long)
  // ---------------------------------------------------------------------
  s.push_back(
      {.name = "settling-3d-limited-16",
       .scene = "settling",
       .summary = "settling-3d-limited at twice the resolution: 16 across at the midplane (20 436 "
                  "particles), 15 orbits",
       .set = "full",
       .params = {{"dim", "3"}, {"n", "16"}, {"variable", "eps"}, {"dust-flux", "limited"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks =
           {list_bound("front_rel_error", {6, 7, 8, 9}, 0.01,
                       "the 17 µm, 46 µm, 130 µm and 360 µm fronts within 1 % of the distance "
                       "fallen (+0.72, +0.07, +0.07 and +0.10 % measured)"),
            list_bound("front_rel_error", {10}, 0.05, "the largest grains (+0.21 % measured)"),
            list_bound("front_error_spacings", {3, 4, 5, 6, 7, 8, 9}, 0.3,
                       "0.77 µm to 360 µm within 0.3 of the local particle spacing (0.24, "
                       "0.19, 0.13, 0.08, 0.02, 0.02, 0.06 measured, fallen 1.0, 2.6, 5.7, 11, "
                       "21, 35, 54 spacings)"),
            fronts("every resolved front at every output by the settling criterion (1 % of "
                   "the fall once fallen 15 spacings, else 0.6 spacing): 0.45 of it used, by "
                   "0.77 um at 9 orbits, fallen 0.6 spacings"),
            known_failure(
                profiles(0.025,
                         "the profile error of each species at every output in units of the "
                         "reference's peak eps_j: settling-3d-limited's 5 % halved, were the error "
                         "first order in the spacing"),
                "issue 32: settling as accurate as it is fast"),
            conserved("dust_mass", 1e-12,
                      "each species' dust mass kept to round-off (5.3e-13 measured; one orbit "
                      "gives the same bits at 1 and 2 threads)")},
       .profile_fields = {"eps1", "eps2", "eps3", "eps4", "eps5", "eps6", "eps7", "eps8", "eps9",
                          "eps10", "rho"}});
  s.push_back(
      {.name = "settling-1d-3200",
       .scene = "settling",
       .summary =
           "settling-1d-800 at four times its resolution, 3200 particles: the fronts from 6 µm "
           "to 1 mm within 1 %",
       .set = "full",
       .params = {{"n", "3200"}},
       .axes = {},
       .resolution = "",
       .resolved_dims = 0,
       .checks = {list_bound("front_rel_error", {5, 6, 7, 8, 9, 10}, 0.01,
                             "6 µm to 1 mm within 1 % of the distance fallen (+0.14, +0.00, -0.01, "
                             "-0.00, -0.00 and -0.01 % measured)"),
                  list_bound("front_rel_error", {4}, 0.05,
                             "2 µm, fallen 0.27 H: within 5 % (+1.50 % measured; +3.55 % with the "
                             "dust on whole particles; 0.77 µm, fallen 0.12 H, +7.1 %)"),
                  list_bound("front_error_spacings", {3, 4, 5, 6, 7, 8, 9}, 0.3,
                             "0.77 µm to 360 µm within 0.3 of the local particle spacing (0.18, "
                             "0.13, 0.04, 0.00, -0.03, -0.02, -0.00 measured, fallen 2.5, 8.6, 29, "
                             "91, 267, 692, 1540 spacings)"),
                  fronts("every resolved front at every output by the settling criterion (1 % of "
                         "the fall once fallen 15 spacings, else 0.6 spacing): 0.46 of it used, by "
                         "46 um at 3 orbits, fallen 47 spacings"),
                  known_failure(
                      profiles(
                          0.0025,
                          "the profile error of each species at every output, L1 over the column "
                          "in units of the reference's peak eps_j: settling-1d-800's 1 % at a "
                          "quarter of the spacing, were the error first order in the spacing"),
                      "issue 32: settling as accurate as it is fast"),
                  conserved("dust_mass", 1e-12, "each species' dust mass kept to round-off")},
       .profile_fields = {"eps1", "eps2", "eps3", "eps4", "eps5", "eps6", "eps7", "eps8", "eps9",
                          "eps10", "rho"}});
  s.push_back(
      {.name = "soundwave-1d-order2-full",
       .scene = "soundwave",
       .summary = "linear sound wave in 1D, n = 64 to 512",
       .set = "full",
       .params = {{"dim", "1"}, {"tmax", "1"}},
       .axes = {axis("n", {"64", "128", "256", "512"})},
       .resolution = "n",
       .resolved_dims = 0,
       // Above 256 per wavelength the error converges more slowly (2.5e-4 A at 1024;
       // the same relative error at A = 1e-6, so linear; not the time step, not the h
       // tolerance).
       .checks = {order("v_g", "L1", 2.0, 0.3, kSmooth), order("rho_g", "L1", 2.0, 0.3, kSmooth)},
       .profile_fields = {"v_g"}});
  s.push_back({.name = "dustywave-twofluid-phantom-3d",
               .scene = "dustywave",
               .summary = "Phantom's 3D two-fluid DUSTYWAVE (64 x 12 x 12 close-packed, co-located "
                          "dust, K = 1000, "
                          "adiabatic, Phantom's quintic kernel at hfact 1), t = 0.5",
               .set = "full",
               .params = {{"dim", "3"},
                          {"kernel", "quintic"},
                          {"hfact", "1.0"},
                          {"eos", "adiabatic"},
                          {"offset", "0"},
                          {"tmax", "0.5"}},
               .axes = {},
               .resolution = "",
               .resolved_dims = 0,
               .checks = {bound("v_g", "L1", 0.0069e-4,
                                "no worse than Phantom's 0.69 % of the amplitude (docs/peers.md)")},
               .profile_fields = {"v_g", "rho_d"}});
  s.push_back(
      {.name = "diffusion-3d-order-full",
       .scene = "diffusion",
       .summary = "one-fluid dust diffusion, 3D, n = 16 to 48",
       .set = "full",
       .params = {{"dim", "3"}, {"tmax", "1"}},
       .axes = {axis("n", {"16", "24", "32", "48"})},
       .resolution = "n",
       .resolved_dims = 0,
       .checks = {order(
           "eps", "L1", 1.0, 0.2,
           "first order while r_c spans few spacings (the front is a kink of eps): 1.0 from 16 "
           "to 24, 1.35 from 32 to 48")},
       .profile_fields = {"eps"}});
  for (Study& phantom : settling_phantom_studies()) s.push_back(std::move(phantom));
  for (Study& stress : stress_studies()) s.push_back(std::move(stress));
  for (Study& timed : work_precision_studies()) s.push_back(std::move(timed));
  return s;
}

}  // namespace

const std::vector<Study>& registry() {
  static const std::vector<Study> studies = all_studies();
  return studies;
}

}  // namespace multigrain::studies
