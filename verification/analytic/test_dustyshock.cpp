// Perfectly coupled dusty shock tube and Sod: initial states, Toro's star states (Toro 2009,
// Table 4.3), Rankine-Hugoniot jump conditions across every shock and contact computed from the
// output columns, Riemann invariants and isentropy inside rarefaction fans, the zero-dust limit,
// the "dust is heavier gas" equivalence, and parameter errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "multigrain/analytic/dustyshock.hpp"
#include "multigrain/analytic/problem.hpp"
#include "multigrain/common/params.hpp"

#include "test_support.hpp"

using namespace multigrain;
using namespace multigrain::analytic;

namespace {

struct Case {
  std::string name;
  DustyShockSetup setup;
};

DustyShockSetup make(bool adiabatic, double dtg, double rhoL, double vL, double PL, double rhoR,
                     double vR, double PR, double gamma = 5.0 / 3.0, double cs = 1.0) {
  DustyShockSetup s;
  s.adiabatic = adiabatic;
  s.dtg = dtg;
  s.rho_L = rhoL;
  s.v_L = vL;
  s.P_L = PL;
  s.rho_R = rhoR;
  s.v_R = vR;
  s.P_R = PR;
  s.gamma = gamma;
  s.cs = cs;
  s.x0 = 0.1;
  return s;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"Sod", make(true, 0.0, 1, 0, 1, 0.125, 0, 0.1, 1.4)},
      {"AdiabaticDusty", make(true, 1.0, 1, 0, 1, 0.125, 0, 0.1)},
      {"AdiabaticDustyReversed", make(true, 1.0, 0.125, 0, 0.1, 1, 0, 1)},
      {"AdiabaticDustyTwoShocks", make(true, 2.0, 1, 1, 1, 0.5, -1, 0.5)},
      {"AdiabaticDustyTwoRarefactions", make(true, 0.5, 1, -0.5, 1, 0.8, 0.5, 0.6)},
      {"IsothermalDusty", make(false, 1.0, 1, 0, 0, 0.125, 0, 0)},
      {"IsothermalDustyReversed", make(false, 3.0, 0.125, 0.2, 0, 1, 0.1, 0, 1.4, 0.7)},
      {"IsothermalDustyTwoShocks", make(false, 1.0, 1, 2, 0, 0.3, -1, 0)},
      {"IsothermalDustyTwoRarefactions", make(false, 3.0, 1, -1, 0, 0.5, 1, 0)},
  };
  return all;
}

// The output state at one point, with the mixture quantities computed here from the columns.
struct Point {
  double rho_g, v_g, rho_d, v_d, P, u;
};

Point at(const DustyShock& s, double t, double x) {
  const std::vector<double> xs{x};
  const Table tab = s.evaluate(t, xs);
  Point p{};
  p.rho_g = tab.column("rho_g")[0];
  p.v_g = tab.column("v_g")[0];
  p.rho_d = tab.column("rho_d")[0];
  p.v_d = tab.column("v_d")[0];
  p.P = tab.column("P_g")[0];
  p.u = s.setup().adiabatic ? tab.column("u_g")[0] : 0.0;
  return p;
}

// Mixture sound speed from the physics (not from the solver): adiabatic sqrt(gamma P/rho),
// isothermal cs sqrt(rho_g/rho) (physics.md eq. 8).
double mixture_c(const DustyShockSetup& s, const Point& p) {
  const double rho = p.rho_g + p.rho_d;
  return s.adiabatic ? std::sqrt(s.gamma * p.P / rho) : s.cs * std::sqrt(p.rho_g / rho);
}

void expect_rel(double a, double b, double scale, double tol, const std::string& what) {
  EXPECT_LE(std::abs(a - b), tol * std::max({std::abs(a), std::abs(b), scale}))
      << what << ": " << a << " vs " << b;
}

// Readable test-parameter names in gtest output.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class RiemannCase : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(RiemannCase, ReproducesInitialStatesAtTimeZero) {
  const auto& s = GetParam().setup;
  const DustyShock sol(s);
  for (double x : {s.x0 - 0.3, s.x0 - 1e-12, s.x0 + 1e-12, s.x0 + 0.4}) {
    const bool left = x < s.x0;
    const Point p = at(sol, 0.0, x);
    const double rho = left ? s.rho_L : s.rho_R, v = left ? s.v_L : s.v_R;
    const double P = s.adiabatic ? (left ? s.P_L : s.P_R) : s.cs * s.cs * rho;
    EXPECT_NEAR(p.rho_g, rho, 1e-14 * rho);
    EXPECT_NEAR(p.rho_d, s.dtg * rho, 1e-14 * rho * (1 + s.dtg));
    EXPECT_NEAR(p.v_g, v, 1e-14);
    EXPECT_NEAR(p.v_d, v, 1e-14);
    EXPECT_NEAR(p.P, P, 1e-14 * P);
    if (s.adiabatic) {
      EXPECT_NEAR(p.u, P / ((s.gamma - 1) * rho), 1e-14 * p.u);
    }
  }
}

TEST_P(RiemannCase, WavesAreOrdered) {
  const DustyShock sol(GetParam().setup);
  const auto& m = sol.mixture();
  EXPECT_LE(m.left_head(), m.left_tail());
  EXPECT_LT(m.left_tail(), m.contact_speed());
  EXPECT_LT(m.contact_speed(), m.right_tail());
  EXPECT_LE(m.right_tail(), m.right_head());
}

// Mass (gas and dust separately), momentum and (adiabatic) energy fluxes in the frame of each
// shock and of the contact, from the output columns just either side of the discontinuity.
TEST_P(RiemannCase, RankineHugoniotAcrossShocksAndContact) {
  const auto& s = GetParam().setup;
  const DustyShock sol(s);
  const auto& m = sol.mixture();
  const double t = 0.2, d = 1e-9;
  std::vector<std::pair<std::string, double>> fronts{{"contact", m.contact_speed()}};
  if (m.left_wave() == ExactRiemann::Wave::kShock) fronts.emplace_back("left shock", m.left_head());
  if (m.right_wave() == ExactRiemann::Wave::kShock)
    fronts.emplace_back("right shock", m.right_head());
  for (const auto& [what, S] : fronts) {
    const double xf = s.x0 + S * t;
    const Point a = at(sol, t, xf - d), b = at(sol, t, xf + d);
    struct Flux {
      double mg, md, mom, energy, scale_m, scale_p, scale_e;
    };
    auto flux = [&](const Point& p) {
      const double wg = p.v_g - S, wd = p.v_d - S, c = mixture_c(s, p);
      const double rho = p.rho_g + p.rho_d;
      Flux f{};
      f.mg = p.rho_g * wg;
      f.md = p.rho_d * wd;
      f.mom = p.rho_g * wg * wg + p.rho_d * wd * wd + p.P;
      f.energy =
          wg * (p.rho_g * p.u + 0.5 * p.rho_g * wg * wg + p.P) + wd * 0.5 * p.rho_d * wd * wd;
      f.scale_m = rho * (std::abs(wg) + c);
      f.scale_p = rho * (wg * wg + c * c);
      f.scale_e = rho * std::pow(std::abs(wg) + c, 3);
      return f;
    };
    const Flux fa = flux(a), fb = flux(b);
    expect_rel(fa.mg, fb.mg, fa.scale_m, 1e-10, what + " gas mass flux");
    expect_rel(fa.md, fb.md, fa.scale_m, 1e-10, what + " dust mass flux");
    expect_rel(fa.mom, fb.mom, fa.scale_p, 1e-10, what + " momentum flux");
    if (s.adiabatic) expect_rel(fa.energy, fb.energy, fa.scale_e, 1e-10, what + " energy flux");
    if (what == "contact") {
      EXPECT_NEAR(a.v_g, b.v_g, 1e-12 * fa.scale_m / (a.rho_g + a.rho_d));
      EXPECT_NEAR(a.P, b.P, 1e-12 * fa.scale_p);
    } else {
      // A real, compressive shock: the downstream side is denser (entropy condition).
      const bool left_shock = what == "left shock";
      const Point& up = left_shock ? a : b;
      const Point& down = left_shock ? b : a;
      EXPECT_GT(down.rho_g, up.rho_g * (1 + 1e-6)) << what;
      // Lax condition: supersonic ahead of the shock, subsonic behind, relative to it.
      EXPECT_GT(std::abs(up.v_g - S), mixture_c(s, up)) << what;
      EXPECT_LT(std::abs(down.v_g - S), mixture_c(s, down)) << what;
    }
  }
}

// Inside a fan: the characteristic through the origin (v -/+ c = xi), the Riemann invariant
// carried from the undisturbed side, and isentropy (adiabatic) or isothermality.
TEST_P(RiemannCase, RarefactionFansKeepInvariants) {
  const auto& s = GetParam().setup;
  const DustyShock sol(s);
  const auto& m = sol.mixture();
  const double t = 0.3;
  int fans = 0;
  for (const bool left : {true, false}) {
    const auto wave = left ? m.left_wave() : m.right_wave();
    if (wave != ExactRiemann::Wave::kRarefaction) continue;
    ++fans;
    const double head = left ? m.left_head() : m.right_head();
    const double tail = left ? m.left_tail() : m.right_tail();
    const double sgn = left ? 1.0 : -1.0;
    const Point K = at(sol, 0.0, left ? s.x0 - 1 : s.x0 + 1);  // undisturbed state
    auto invariant = [&](const Point& p) {
      const double c = mixture_c(s, p), rho = p.rho_g + p.rho_d;
      return s.adiabatic ? p.v_g + sgn * 2 * c / (s.gamma - 1) : p.v_g + sgn * c * std::log(rho);
    };
    for (double f : {0.01, 0.25, 0.5, 0.75, 0.99}) {
      const double xi = head + f * (tail - head);
      const Point p = at(sol, t, s.x0 + xi * t);
      const double c = mixture_c(s, p);
      EXPECT_NEAR(p.v_g - sgn * c, xi, 1e-12 * (std::abs(xi) + c));
      EXPECT_NEAR(invariant(p), invariant(K), 1e-12 * (std::abs(invariant(K)) + c));
      if (s.adiabatic) {
        const double ent = p.P / std::pow(p.rho_g + p.rho_d, s.gamma);
        const double entK = K.P / std::pow(K.rho_g + K.rho_d, s.gamma);
        EXPECT_NEAR(ent, entK, 1e-12 * entK);
      }
      EXPECT_NEAR(p.rho_d, s.dtg * p.rho_g, 1e-14 * p.rho_d + 1e-300);
      EXPECT_EQ(p.v_d, p.v_g);
    }
    // The fan joins the star state continuously at its tail.
    const Point in = at(sol, t, s.x0 + (tail - sgn * 1e-9) * t);
    const double rho_star = left ? m.rho_star_left() : m.rho_star_right();
    EXPECT_NEAR(in.rho_g + in.rho_d, rho_star, 1e-7 * rho_star);
    EXPECT_NEAR(in.v_g, m.v_star(), 1e-7);
  }
  if (GetParam().name.find("TwoShocks") == std::string::npos) {
    EXPECT_GE(fans, 1);
  }
}

INSTANTIATE_TEST_SUITE_P(DustyShock, RiemannCase, ::testing::ValuesIn(cases()),
                         [](const auto& param_info) { return param_info.param.name; });

// Toro (2009), Table 4.3: exact star states of his five test problems (gamma = 1.4).
TEST(SodRiemann, ToroTable43StarStates) {
  struct Row {
    double rhoL, vL, PL, rhoR, vR, PR;
    double p, u, rhoSL, rhoSR;
    double tol;  // the table's last printed digit
  };
  const std::vector<Row> rows = {
      {1, 0, 1, 0.125, 0, 0.1, 0.30313, 0.92745, 0.42632, 0.26557, 1e-5},
      {1, -2, 0.4, 1, 2, 0.4, 0.00189, 0.0, 0.02185, 0.02185, 1e-5},
      {1, 0, 1000, 1, 0, 0.01, 460.894, 19.5975, 0.57506, 5.99924, 1e-3},
      {1, 0, 0.01, 1, 0, 100, 46.0950, -6.19633, 5.99242, 0.57511, 1e-4},
      {5.99924, 19.5975, 460.894, 5.99242, -6.19633, 46.0950, 1691.64, 8.68975, 14.2823, 31.0426,
       1e-2},
  };
  for (const auto& r : rows) {
    DustyShockSetup s = make(true, 0.0, r.rhoL, r.vL, r.PL, r.rhoR, r.vR, r.PR, 1.4);
    const DustyShock sol(s);
    const auto& m = sol.mixture();
    EXPECT_NEAR(m.p_star(), r.p, r.tol) << "p* for PL = " << r.PL;
    EXPECT_NEAR(m.v_star(), r.u, r.tol) << "u* for PL = " << r.PL;
    EXPECT_NEAR(sol.gas_density_star_left(), r.rhoSL, r.tol) << "rho*L for PL = " << r.PL;
    EXPECT_NEAR(sol.gas_density_star_right(), r.rhoSR, r.tol) << "rho*R for PL = " << r.PL;
  }
}

TEST(SodRiemann, ClassicalStarStateToOneInTenToTheFive) {
  const ProblemInfo& sod = find_problem("sod");
  const ParamValues v = ParamValues::parse(sod.params, {});
  const std::vector<double> x{0.05};  // inside the star region, left of the contact, at t = 0.2
  const Table tab = sod.evaluate(v, 0.2, x);
  EXPECT_EQ(tab.names, (std::vector<std::string>{"x", "rho_g", "v_g", "P_g", "u_g"}));
  EXPECT_NEAR(tab.column("P_g")[0], 0.30313, 1e-5);
  EXPECT_NEAR(tab.column("v_g")[0], 0.92745, 1e-5);
  EXPECT_NEAR(tab.column("rho_g")[0], 0.42632, 1e-5);
  const std::vector<double> xr{0.25};  // between the contact (0.185) and the shock (0.351)
  EXPECT_NEAR(sod.evaluate(v, 0.2, xr).column("rho_g")[0], 0.26557, 1e-5);
}

TEST(SodRiemann, ZeroDustDustyShockEqualsSod) {
  const ProblemInfo& sod = find_problem("sod");
  const ProblemInfo& dusty = find_problem("dustyshock");
  for (const std::string eos : {"adiabatic", "isothermal"}) {
    std::map<std::string, std::string> given{{"eos", eos}};
    if (eos == "adiabatic") given["gamma"] = "1.4";
    const ParamValues vs = ParamValues::parse(sod.params, given);
    given["dtg"] = "0";
    const ParamValues vd = ParamValues::parse(dusty.params, given);
    std::vector<double> x;
    for (int i = 0; i <= 200; ++i) x.push_back(-0.5 + 0.005 * i);
    const Table a = sod.evaluate(vs, 0.2, x), b = dusty.evaluate(vd, 0.2, x);
    for (const std::string c : {"x", "rho_g", "v_g", "P_g"})
      for (std::size_t i = 0; i < x.size(); ++i)
        EXPECT_DOUBLE_EQ(a.column(c)[i], b.column(c)[i]) << eos << " " << c << " x=" << x[i];
    if (eos == "adiabatic") {
      for (std::size_t i = 0; i < x.size(); ++i)
        EXPECT_DOUBLE_EQ(a.column("u_g")[i], b.column("u_g")[i]);
    }
    for (double r : b.column("rho_d")) EXPECT_EQ(r, 0.0);
  }
}

// Perfectly coupled dust only adds inertia: the dusty tube is a gas-only tube with density
// (1 + d) rho_g and the same pressure (adiabatic), or with sound speed cs/sqrt(1 + d)
// (isothermal; the isothermal Riemann problem is invariant under scaling of the density).
TEST(DustyShockRiemann, DustActsAsHeavierGas) {
  const double d = 1.5;
  std::vector<double> x;
  for (int i = 0; i <= 100; ++i) x.push_back(-0.5 + 0.01 * i);
  {
    const DustyShock dusty(make(true, d, 1, 0.1, 1, 0.125, -0.2, 0.1));
    const DustyShock gas(make(true, 0, 1 + d, 0.1, 1, 0.125 * (1 + d), -0.2, 0.1));
    const Table a = dusty.evaluate(0.2, x), b = gas.evaluate(0.2, x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_NEAR(a.column("v_g")[i], b.column("v_g")[i], 1e-13);
      EXPECT_NEAR(a.column("P_g")[i], b.column("P_g")[i], 1e-13);
      EXPECT_NEAR(a.column("rho_g")[i] + a.column("rho_d")[i], b.column("rho_g")[i], 1e-13);
    }
  }
  {
    DustyShockSetup ds = make(false, d, 1, 0.1, 0, 0.125, -0.2, 0);
    DustyShockSetup gs = ds;
    gs.dtg = 0;
    gs.cs = ds.cs / std::sqrt(1 + d);
    const Table a = DustyShock(ds).evaluate(0.2, x), b = DustyShock(gs).evaluate(0.2, x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_NEAR(a.column("v_g")[i], b.column("v_g")[i], 1e-13);
      EXPECT_NEAR(a.column("rho_g")[i], b.column("rho_g")[i], 1e-13);
      EXPECT_NEAR(a.column("P_g")[i], (1 + d) * b.column("P_g")[i], 1e-13);
    }
  }
}

TEST(DustyShockRiemann, BadParametersThrowNamingTheParameter) {
  auto message = [](auto&& f) { return multigrain::test_support::parameter_error_message(f); };
  auto with = [](auto change) {
    DustyShockSetup s;
    change(s);
    return [s] { DustyShock sol(s); };
  };
  EXPECT_NE(message(with([](auto& s) { s.rho_L = -1; })).find("--rhoL"), std::string::npos);
  EXPECT_NE(message(with([](auto& s) { s.rho_R = 0; })).find("--rhoR"), std::string::npos);
  EXPECT_NE(message(with([](auto& s) { s.P_R = -0.1; })).find("--PR"), std::string::npos);
  EXPECT_NE(message(with([](auto& s) { s.dtg = -1; })).find("--dtg"), std::string::npos);
  EXPECT_NE(message(with([](auto& s) { s.gamma = 1; })).find("--gamma"), std::string::npos);
  const std::string vac = message(with([](auto& s) {
    s.v_L = -5;
    s.v_R = 5;
  }));
  EXPECT_NE(vac.find("vacuum"), std::string::npos) << vac;
  EXPECT_NE(vac.find("--vL"), std::string::npos) << vac;
  // Isothermal rarefactions never reach vacuum: the same data are fine.
  EXPECT_EQ(message(with([](auto& s) {
              s.adiabatic = false;
              s.v_L = -5;
              s.v_R = 5;
            })),
            "(no ParameterError)");
  const ProblemInfo& p = find_problem("dustyshock");
  const std::string iso = message([&] {
    const ParamValues v = ParamValues::parse(p.params, {{"eos", "isothermal"}, {"PL", "2"}});
    (void)p.evaluate(v, 0.2, {0.0});
  });
  EXPECT_NE(iso.find("--PL"), std::string::npos) << iso;
  const std::string neg = message([&] {
    (void)ParamValues::parse(p.params, {{"rhoR", "-0.125"}});
  });
  EXPECT_NE(neg.find("rhoR"), std::string::npos) << neg;
}
