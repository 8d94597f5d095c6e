// Perfectly coupled dusty shock tube and Sod shock tube (see dustyshock.hpp; Toro 2009 ch. 4).
#include "multigrain/analytic/dustyshock.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "multigrain/common/params.hpp"
#include "problems.hpp"

namespace multigrain::analytic {

void DustyShockSetup::validate() const {
  auto require = [](bool ok, const std::string& msg) {
    if (!ok) throw ParameterError(msg);
  };
  require(rho_L > 0 && std::isfinite(rho_L), "parameter --rhoL must be in (0, inf)");
  require(rho_R > 0 && std::isfinite(rho_R), "parameter --rhoR must be in (0, inf)");
  require(std::isfinite(v_L), "parameter --vL must be finite");
  require(std::isfinite(v_R), "parameter --vR must be finite");
  require(std::isfinite(x0), "parameter --x0 must be finite");
  require(dtg >= 0 && std::isfinite(dtg), "parameter --dtg must be in [0, inf)");
  if (adiabatic) {
    require(gamma > 1 && std::isfinite(gamma), "parameter --gamma must be in (1, inf)");
    require(P_L > 0 && std::isfinite(P_L), "parameter --PL must be in (0, inf)");
    require(P_R > 0 && std::isfinite(P_R), "parameter --PR must be in (0, inf)");
  } else {
    require(cs > 0 && std::isfinite(cs), "parameter --cs must be in (0, inf)");
  }
}

namespace {

ExactRiemann mixture_solution(const DustyShockSetup& s) {
  s.validate();
  const double f = 1.0 + s.dtg;  // rho = (1 + d) rho_g
  const ExactRiemann::State L{f * s.rho_L, s.v_L, s.P_L}, R{f * s.rho_R, s.v_R, s.P_R};
  // Isothermal: P_g = cs^2 rho_g = (cs^2/(1 + d)) rho, so c~ = cs/sqrt(1 + d) (physics.md eq. 8).
  return s.adiabatic ? ExactRiemann::adiabatic(L, R, s.gamma)
                     : ExactRiemann::isothermal(L, R, s.cs / std::sqrt(f));
}

}  // namespace

DustyShock::DustyShock(DustyShockSetup setup)
    : setup_(std::move(setup)), mix_(mixture_solution(setup_)) {}

double DustyShock::gas_density_star_left() const {
  return mix_.rho_star_left() / (1.0 + setup_.dtg);
}
double DustyShock::gas_density_star_right() const {
  return mix_.rho_star_right() / (1.0 + setup_.dtg);
}

Table DustyShock::evaluate(double t, std::span<const double> x, bool dust_columns) const {
  if (!(t >= 0 && std::isfinite(t))) throw ParameterError("parameter --t must be in [0, inf)");
  const std::size_t m = x.size();
  const double f = 1.0 + setup_.dtg;
  Table table;
  std::vector<std::vector<double>> cols;
  std::vector<std::string> names{"x", "rho_g", "v_g"};
  if (dust_columns) {
    names.emplace_back("rho_d");
    names.emplace_back("v_d");
  }
  names.emplace_back("P_g");
  if (setup_.adiabatic) names.emplace_back("u_g");
  for (const auto& n : names) table.add(n, m);
  auto col = [&](const std::string& n) -> std::vector<double>& {
    for (std::size_t c = 0; c < table.names.size(); ++c)
      if (table.names[c] == n) return table.columns[c];
    throw std::logic_error("DustyShock: missing column " + n);
  };
  auto& xs = col("x");
  auto& rg = col("rho_g");
  auto& vg = col("v_g");
  auto& P = col("P_g");
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m; ++i) {
    xs[i] = x[i];
    const double dx = x[i] - setup_.x0;
    const double xi = t > 0 ? dx / t : (dx < 0 ? -inf : inf);
    const ExactRiemann::State s = mix_.sample(xi);
    // Split the mixture: rho_g = rho/(1 + d), rho_d = d rho/(1 + d), v_g = v_d = v, P_g = P.
    rg[i] = s.rho / f;
    vg[i] = s.v;
    // Isothermal: P_g = cs^2 rho_g exactly (the mixture carries c~^2 rho with c~^2 = cs^2/(1+d)).
    P[i] = setup_.adiabatic ? s.P : setup_.cs * setup_.cs * rg[i];
    if (dust_columns) {
      col("rho_d")[i] = setup_.dtg * s.rho / f;
      col("v_d")[i] = s.v;
    }
    if (setup_.adiabatic) col("u_g")[i] = s.P / ((setup_.gamma - 1.0) * rg[i]);
  }
  return table;
}

namespace {

std::vector<ParamSpec> riemann_param_specs(const std::string& default_gamma) {
  return {
      choice("eos", "adiabatic", {"isothermal", "adiabatic"}, "gas equation of state"),
      number("gamma", default_gamma, "", "adiabatic index (adiabatic only)", 1.0, 1e3, true, false),
      positive("cs", "1", "velocity", "isothermal sound speed, P_g = cs^2 rho_g (isothermal only)"),
      positive("rhoL", "1", "density", "gas density left of x0"),
      positive("rhoR", "0.125", "density", "gas density right of x0"),
      positive("PL", "1", "pressure", "gas pressure left of x0 (adiabatic only)"),
      positive("PR", "0.1", "pressure", "gas pressure right of x0 (adiabatic only)"),
      number("vL", "0", "velocity", "velocity left of x0 (gas and dust)", -1e30, 1e30),
      number("vR", "0", "velocity", "velocity right of x0 (gas and dust)", -1e30, 1e30),
      number("x0", "0", "length", "initial interface position", -1e30, 1e30),
  };
}

DustyShockSetup riemann_setup(const ParamValues& v) {
  DustyShockSetup s;
  s.adiabatic = v.choice("eos") == "adiabatic";
  // Parameters that the chosen gas law ignores are an error rather than silently unused.
  for (const char* name :
       s.adiabatic ? std::vector<const char*>{"cs"} : std::vector<const char*>{"gamma", "PL", "PR"})
    if (v.was_given(name))
      throw ParameterError(
          fmt::format("parameter --{} does not apply with --eos {}", name, v.choice("eos")));
  s.gamma = v.number("gamma");
  s.cs = v.number("cs");
  s.rho_L = v.number("rhoL");
  s.rho_R = v.number("rhoR");
  s.P_L = v.number("PL");
  s.P_R = v.number("PR");
  s.v_L = v.number("vL");
  s.v_R = v.number("vR");
  s.x0 = v.number("x0");
  return s;
}

}  // namespace

ProblemInfo dustyshock_problem() {
  ProblemInfo p;
  p.name = "dustyshock";
  p.summary = "shock tube in a perfectly coupled gas + dust mixture (exact Riemann, c~)";
  p.params = riemann_param_specs("1.6666666666666667");
  p.params.push_back(non_negative("dtg", "1", "", "uniform dust-to-gas ratio rho_d/rho_g"));
  p.default_t = "0.2";
  p.default_x = "-0.5:0.5:11";
  p.evaluate = [](const ParamValues& v, double t, const std::vector<double>& x) {
    DustyShockSetup s = riemann_setup(v);
    s.dtg = v.number("dtg");
    return DustyShock(s).evaluate(t, x, true);
  };
  return p;
}

ProblemInfo sod_problem() {
  ProblemInfo p;
  p.name = "sod";
  p.summary = "gas-only shock tube (Sod 1978; exact Riemann solution)";
  p.params = riemann_param_specs("1.4");
  p.default_t = "0.2";
  p.default_x = "-0.5:0.5:11";
  p.evaluate = [](const ParamValues& v, double t, const std::vector<double>& x) {
    DustyShockSetup s = riemann_setup(v);
    s.dtg = 0.0;
    return DustyShock(s).evaluate(t, x, false);
  };
  return p;
}

}  // namespace multigrain::analytic
