// The stress matrix: each dust method at the edges of its allowed range (eps_j from 1e-12 to a
// total of 0.99, stopping times from 1e-8 to ten orbits, 1 to 100 species, K from 1e-3 to 1e8).
// Each cell must finish with no NaN, every eps_j in [0, 1), its conservation to its bound and,
// where an exact solution holds there, its error within the bound of an error model. The report
// shows all cells as one table (every study with a `sane` check).
#include "check_builders.hpp"

namespace multigrain::studies::detail {
namespace {

/// One cell: its parameters, the field its error bound judges (none: sanity and conservation
/// only), that bound and why, and its momentum bound.
struct Cell {
  std::string label{};
  std::map<std::string, std::string> params{};
  std::string field{};  // "" = no exact-solution bound in this cell
  double bound = 0.0;
  std::string reason{};
  double momentum = 1e-10;
  std::string momentum_reason{};
};

const char* kMomentum =
    "pair forces and drag are antisymmetric pair by pair: round-off of the sums over ~1e3 steps "
    "(1e-16 each), relative to the initial sum m|v|";
// Linear waves: amplitude A = 1e-4; at 100 particles per wavelength the second-order error of
// the cubic kernel over one period is ~1 % of A (soundwave-1d-order2), so 2 % of A bounds it.
const char* kWaveV = "2 % of A c_s: the second-order error at 100 per wavelength (~1 % of A)";
const char* kWaveRhoD = "2 % of A rho_d: the second-order error at 100 per wavelength";

Axis cells_axis(const std::vector<Cell>& cells) {
  Axis a{"cell", {}};
  for (const Cell& c : cells) a.values.push_back({c.label, c.params});
  return a;
}

void add_cell_checks(const std::vector<Cell>& cells, std::vector<Check>& checks) {
  for (const Cell& c : cells) {
    if (!c.field.empty())
      checks.push_back(only(bound(c.field, "L1", c.bound, c.reason), {{"cell", c.label}}));
    checks.push_back(only(conserved("momentum", c.momentum,
                                    c.momentum_reason.empty() ? kMomentum : c.momentum_reason),
                          {{"cell", c.label}}));
  }
}

Study stress_study(std::string name, std::string scene, std::string summary,
                   std::map<std::string, std::string> params, const std::vector<Cell>& cells,
                   std::vector<Axis> more_axes, std::vector<Check> checks) {
  Study s;
  s.name = std::move(name);
  s.scene = std::move(scene);
  s.summary = std::move(summary);
  s.set = "quick";
  s.params = std::move(params);
  s.axes = {cells_axis(cells)};
  for (Axis& a : more_axes) s.axes.push_back(std::move(a));
  s.resolution = "";
  checks.insert(checks.begin(),
                sane("no NaN, every eps_j in [0, 1) and their sum below 1, at the range's edge"));
  add_cell_checks(cells, checks);
  s.checks = std::move(checks);
  return s;
}

}  // namespace

std::vector<Study> stress_studies() {
  std::vector<Study> out;

  // One-fluid MULTIGRAIN on the 1D DUSTYWAVE (one period, 100 per wavelength), each cell with
  // each of the four dust variables.
  const std::vector<Cell> wave_one_fluid = {
      {"eps-1e-12", {{"rhod", "1e-12"}, {"tau", "1e-3"}}, "v", 2e-6, kWaveV},
      {"eps-1e-12-and-0.5", {{"rhod", "1e-12,1"}, {"tau", "1e-3"}}, "v", 2e-6, kWaveV},
      {"total-0.99", {{"rhod", "99"}, {"tau", "1e-3"}}, "rho_d", 2e-4, kWaveRhoD},
      {"total-0.99-adiabatic",
       {{"rhod", "99"}, {"K", "1e4"}, {"eos", "adiabatic"}},
       "rho_d",
       2e-4,
       kWaveRhoD},
      {"ts-1e-8", {{"tau", "1e-8"}}, "v", 2e-6, kWaveV},
      {"K-1e8", {{"K", "1e8"}}, "v", 2e-6, kWaveV},
      {"ts-0.3",
       {{"tau", "0.3"}},
       "v",
       3.5e-4,
       "k c_s tau = 1.9: the terminal-velocity approximation errs by ~(k c_s tau)^2 A = 3.5e-4 "
       "(the scene warns)"},
      {"species-100",
       {{"species", "100"}, {"rhod", "0.01"}, {"tau", "1e-4:1e-2:100"}},
       "v",
       2e-6,
       kWaveV},
  };
  out.push_back(stress_study(
      "stress-onefluid-dustywave", "dustywave",
      "stress matrix, one-fluid: DUSTYWAVE at eps_j = 1e-12, a total of 0.99, t_s from 1e-8 to "
      "0.3, K = 1e8, 100 species; each cell with the four dust variables",
      {{"method", "onefluid"}}, wave_one_fluid,
      {axis("variable", {"theta", "sqrt-eps-rho", "sqrt-dtg", "eps"})},
      {conserved("dust_mass", 1e-8,
                 "theta, eps and s keep each species' dust mass to round-off (1e-15 measured); "
                 "S = sqrt(eps rho) carries the compression term, whose time-integration error "
                 "is second order in the amplitude, A^2 = 1e-8 (3e-11 measured)")}));

  // One-fluid settling columns (1D, 50 particles, one orbit): the stopping time from 1e-8 of an
  // orbit (1 nm grains) to ten orbits (10 m grains at St ~ 60, the TVA cap at 1/Omega on).
  const char* kColumn =
      "the settling column at 50 particles, one orbit: its eps L1 against the TVA reference is "
      "a few % of eps0 at this resolution (settling-1d); 5 % of eps0 bounds it";
  const std::vector<Cell> columns = {
      {"ts-1e-8-orbits", {{"sizes", "1e-3"}}, "eps1", 5e-4, kColumn},
      {"eps-1e-12", {{"sizes", "100"}, {"dtg", "1e-12"}}, "eps1", 5e-14, kColumn},
      {"total-0.99", {{"sizes", "1"}, {"dtg", "99"}}, "eps1", 0.05, kColumn},
      {"ts-10-orbits", {{"sizes", "1e7"}, {"dust-flux-limit", "tva"}}, "", 0.0, ""},
      {"species-100",
       {{"species", "100"}, {"smin", "0.01"}, {"smax", "1e4"}, {"dust-flux-limit", "tva"}},
       "",
       0.0,
       ""},
  };
  out.push_back(stress_study(
      "stress-onefluid-settling", "settling",
      "stress matrix, one-fluid: 1D settling columns from 1 nm to 10 m grains (t_s from 1e-8 "
      "to 10 orbits, TVA cap on past St = 1), eps from 1e-12 to 0.99, 100 sizes",
      {{"n", "50"}, {"orbits", "1"}, {"outputs", "0"}}, columns, {},
      {conserved("dust_mass", 1e-12,
                 "theta keeps each species' dust mass to round-off (1e-15 measured over ~1e3 "
                 "steps)")}));

  // Two-fluid DUSTYBOX (1D, 32 particles, t = 1) and DUSTYWAVE (1D, 100 per wavelength).
  const char* kBox =
      "the implicit drag's time error at the Courant step, second order in dt/t_s and at most "
      "2e-3 of the velocity jump (dustybox-drag-laws)";
  const std::vector<Cell> boxes = {
      {"K-1e-3", {{"K", "1e-3"}}, "v_g", 2e-3, kBox},
      {"K-1e8", {{"K", "1e8"}}, "v_g", 2e-3, kBox},
      {"ts-1e-8", {{"ts", "1e-8"}}, "v_g", 2e-3, kBox},
      {"tau-10", {{"tau", "10"}}, "v_g", 2e-3, kBox},
      {"eps-1e-12",
       {{"rhod", "1e-12"}},
       "v_d",
       2e-3,
       kBox,
       1e-4,
       "the momentum scale sum m|v| is the dust's, 1e-12 of the gas mass: the gas's round-off "
       "(1e-16 of its pressure sums, over ~100 steps) is 1e-6 of it (3.4e-6 measured)"},
      {"total-0.99", {{"rhod", "99"}}, "v_g", 2e-3, kBox},
      {"species-100",
       {{"species", "100"}, {"rhod", "0.01"}, {"K", "0.01:1000:100"}},
       "v_g",
       2e-3,
       kBox},
      {"eps-1e-12-and-K-1e8",
       {{"rhod", "1e-12,1"}, {"vd", "1,-1"}, {"K", "1,1e8"}},
       "v_g",
       2e-3,
       kBox},
  };
  out.push_back(stress_study(
      "stress-twofluid-dustybox", "dustybox",
      "stress matrix, two-fluid: DUSTYBOX (1D) with K from 1e-3 to 1e8, t_s = 1e-8, tau = 10, "
      "eps_j = 1e-12, a dust-to-gas ratio of 99, 100 phases",
      {{"dim", "1"}, {"n", "32"}}, boxes, {}, {}));
  const std::vector<Cell> waves = {
      {"K-1e-3", {{"K", "1e-3"}}, "v_g", 4e-6, "2 % of A c_s at 100 per wavelength, as one-fluid"},
      {"K-1e8", {{"K", "1e8"}}, "v_g", 4e-6, "as K-1e-3: the implicit drag at dt/t_s ~ 1e6"},
      {"eps-1e-12", {{"rhod", "1e-12"}}, "v_g", 4e-6, "as K-1e-3"},
      {"total-0.99",
       {{"rhod", "99"}, {"K", "1e4"}},
       "rho_d",
       1e-3,
       "h = 0.012 >> c_s t_s = 1e-4: the over-damped regime of two-fluid drag (Laibe & Price "
       "2012a, their eq. 26); the MC reconstruction of Price & Laibe (2020) leaves a few % of "
       "A rho_d, so 10 % of A rho_d = 1e-3"},
      {"species-100",
       {{"species", "100"}, {"rhod", "0.01"}, {"K", "0.01:1000:100"}},
       "v_g",
       4e-6,
       "as K-1e-3"},
  };
  out.push_back(stress_study("stress-twofluid-dustywave", "dustywave",
                             "stress matrix, two-fluid: DUSTYWAVE (1D) with K = 1e-3 and 1e8, "
                             "eps = 1e-12, a dust-to-gas ratio of 99 at K = 1e4, 100 phases",
                             {{"method", "twofluid"}}, waves, {}, {}));
  return out;
}

}  // namespace multigrain::studies::detail
