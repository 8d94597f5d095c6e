// DUSTYWAVE exact solution (see dustywave.hpp; Laibe & Price 2011, MNRAS 418, 1491).
#include "multigrain/analytic/dustywave.hpp"
#include "multigrain/common/mutants.hpp"

#include <fmt/format.h>
#include <gsl/gsl_poly.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "gsl_errors.hpp"
#include "multigrain/common/params.hpp"
#include "problems.hpp"

namespace multigrain::analytic {

void DustyWaveSetup::validate() const {
  auto require = [](bool ok, const std::string& msg) {
    if (!ok) throw ParameterError(msg);
  };
  require(rho_g > 0 && std::isfinite(rho_g), "parameter --rhog must be in (0, inf)");
  require(cs > 0 && std::isfinite(cs), "parameter --cs must be in (0, inf)");
  require(L > 0 && std::isfinite(L), "parameter --L must be in (0, inf)");
  require(mode >= 1, "parameter --mode must be an integer >= 1");
  require(!adiabatic || gamma > 1, "parameter --gamma must be in (1, inf) for adiabatic gas");
  require(!rho_d.empty(), "parameter --rhod needs at least one species");
  require(rho_d.size() == K.size(), "parameters --rhod and --K must have one value per species");
  for (double r : rho_d) require(r > 0 && std::isfinite(r), "parameter --rhod must be in (0, inf)");
  for (double k : K) require(k >= 0 && std::isfinite(k), "parameter --K must be in [0, inf)");
}

namespace {

Eigen::VectorXcd default_amplitudes(const DustyWaveSetup& s) {
  // sin(kx) = Re[-i e^{ikx}]: every phase starts with rho = rho0 (1 + A sin kx) and
  // v = vfac A cs sin kx; the adiabatic gas starts isentropic (dP = cs^2 drho).
  const std::size_t n = s.rho_d.size();
  const int gas = s.adiabatic ? 3 : 2;
  Eigen::VectorXcd X(gas + 2 * int(n));
  const std::complex<double> minus_i(0.0, -1.0);
  X(0) = minus_i * s.amp * s.rho_g;
  X(1) = minus_i * s.amp * s.vfac * s.cs;
  if (s.adiabatic) X(2) = minus_i * s.amp * s.rho_g * s.cs * s.cs;
  for (std::size_t j = 0; j < n; ++j) {
    X(gas + 2 * int(j)) = minus_i * s.amp * s.rho_d[j];
    X(gas + 2 * int(j) + 1) = minus_i * s.amp * s.vfac * s.cs;
  }
  return X;
}

}  // namespace

DustyWave::DustyWave(DustyWaveSetup setup) : DustyWave(setup, default_amplitudes(setup)) {}

DustyWave::DustyWave(DustyWaveSetup setup, Eigen::VectorXcd initial_amplitudes)
    : setup_(std::move(setup)), X0_(std::move(initial_amplitudes)) {
  setup_.validate();
  gas_vars_ = setup_.adiabatic ? 3 : 2;
  k_ = 2.0 * std::numbers::pi * setup_.mode / setup_.L;
  const int n = gas_vars_ + 2 * int(species());
  if (X0_.size() != n) throw ParameterError("DustyWave: initial amplitudes have the wrong size");
  const Complex ik(0.0, k_);
  const double rg = setup_.rho_g, cs2 = setup_.cs * setup_.cs;
  A_ = Eigen::MatrixXcd::Zero(n, n);
  // Linearised (1), (3) [and the pressure form of (5)]; drag heating is second order.
  A_(0, 1) = -ik * rg;
  if (setup_.adiabatic) {
    A_(1, 2) = -ik / rg;        // -d(dP)/dx / rho_g
    A_(2, 1) = -ik * rg * cs2;  // dP/dt = -gamma P0 div v = -rho_g cs^2 div v
  } else {
    A_(1, 0) = -ik * cs2 / rg;  // isothermal: dP = cs^2 drho_g
  }
  for (std::size_t j = 0; j < species(); ++j) {
    const int r = rho_d_index(j), v = v_d_index(j);
    // The reference-dustywave mutant (common/mutants.hpp): drag coefficients 5 % high.
#if defined(MULTIGRAIN_MUTANTS)
    const double K = setup_.K[j] * mutants::factor("reference-dustywave", 1.05);
#else
    const double K = setup_.K[j];
#endif
    const double rd = setup_.rho_d[j];
    A_(r, v) = -ik * rd;  // (2)
    A_(1, v) += K / rg;   // (3): gas pulled towards each dust species
    A_(1, 1) -= K / rg;
    A_(v, v) = -K / rd;  // (4)
    A_(v, 1) = K / rd;
  }
  // Scaling and squaring loses the wave to round-off as the drag rate outruns it: against a
  // long-double exp(At) (1 species, rho_g = rho_d = 1, t = 0.3) the error relative to the
  // perturbation is 2e-12 at a rate of 3e5 k cs, 3e-9 at 3e7 and 4e-7 at 3e9, 5 % at 3e14 (K =
  // 1e15 printed a wave 5 % off, and K = 1e25 none at all). Refused past 1e8 k cs.
  // A trace species (rho_d/rho_g <= 1e-10) that is that stiff is solved apart (trace_solution):
  // its backreaction is below 1e-10 of the wave, and the rest is exact. A trace of 1e-12 at K =
  // 1e3 had given the gas's wave 0.7 % off, through a rate of 1e15.
  constexpr double kMaxStiffness = 1e8, kTrace = 1e-10;
  std::vector<std::size_t> solved;
  for (std::size_t j = 0; j < species(); ++j) {
    const double per_K = 1.0 / setup_.rho_d[j] + 1.0 / setup_.rho_g;
    const double rate = setup_.K[j] * per_K, wave = k_ * setup_.cs;
    if (rate <= kMaxStiffness * wave) {
      solved.push_back(j);
    } else if (setup_.rho_d[j] <= kTrace * setup_.rho_g) {
      trace_.push_back(j);
    } else {
      throw ParameterError(fmt::format(
          "parameter --K: species {}'s drag rate K (1/rho_d + 1/rho_g) = {:g} is {:g} times the "
          "wave's k cs; exp(A t) is exact to 1e-8 of the wave only up to 1e8 times (K <= {:g} "
          "here); the perfectly coupled limit is the dusty sound wave of speed "
          "cs sqrt(rho_g/rho)",
          j + 1, rate, rate / wave, kMaxStiffness * wave / per_K));
    }
  }
  // The system solved by exp(A t): the gas and the species that are not trace ones.
  std::vector<int> rows;
  for (int g = 0; g < gas_vars_; ++g) rows.push_back(g);
  for (std::size_t j : solved) {
    rows.push_back(rho_d_index(j));
    rows.push_back(v_d_index(j));
  }
  const auto m = Eigen::Index(rows.size());
  A_solved_ = Eigen::MatrixXcd::Zero(m, m);
  X0_solved_ = Eigen::VectorXcd(m);
  for (Eigen::Index a = 0; a < m; ++a) {
    X0_solved_(a) = X0_(rows[std::size_t(a)]);
    for (Eigen::Index b = 0; b < m; ++b)
      A_solved_(a, b) = A_(rows[std::size_t(a)], rows[std::size_t(b)]);
  }
  for (std::size_t j : trace_) A_solved_(1, 1) += setup_.K[j] / rg;  // its drag on the gas: none
  solved_rows_ = std::move(rows);
  if (!trace_.empty()) {
    // The gas velocity as a sum of modes, v_g(t) = sum_i a_i e^{lambda_i t}, drives the traces.
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> modes(A_solved_);
    const Eigen::FullPivLU<Eigen::MatrixXcd> lu(modes.eigenvectors());
    if (modes.info() != Eigen::Success || !lu.isInvertible() || lu.rcond() < 1e-10)
      throw ParameterError(
          "dustywave: the gas's modes have no well-conditioned basis to drive the trace dust "
          "species (rho_d <= 1e-10 rho_g) with; give them a weaker drag");
    const Eigen::VectorXcd c = lu.solve(X0_solved_);
    mode_rates_ = modes.eigenvalues();
    gas_velocity_modes_ = modes.eigenvectors().row(1).transpose().cwiseProduct(c);
  }
  stationary_after_ = stationary_time();
}

double DustyWave::stationary_time() const {
  // A species without drag streams freely (its density grows as t): never stationary.
  for (double K : setup_.K)
    if (K == 0.0) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXcd lambda =
      Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(A_solved_, false).eigenvalues();
  const double scale = A_solved_.cwiseAbs().maxCoeff();
  double slowest = std::numeric_limits<double>::infinity();
  for (const auto& l : lambda) {
    if (std::abs(l) <= 1e-10 * scale) continue;  // a stationary mode (dust at rest, gas uniform)
    slowest = std::min(slowest, -l.real());
  }
  // e^{-40} = 4e-18: every moving mode at round-off of its start.
  return slowest > 0 ? 40.0 / slowest : std::numeric_limits<double>::infinity();
}

Eigen::VectorXcd DustyWave::amplitudes(double t) const {
  // Past the time every moving mode has decayed to round-off the state no longer changes:
  // evaluated there, as the limit t -> inf. Scaling and squaring at t = 1e300 had lost the
  // stationary dust density (1 - 6.3e-7 at x = 0, K = 1000) and printed the background.
  const double t_eval = std::min(t, stationary_after_);
  constexpr double kMaxPhase = 1e10;  // radians: past it, an undamped phase is round-off
  if (k_ * setup_.cs * t_eval > kMaxPhase)
    throw ParameterError(fmt::format(
        "parameter --t: {} puts the wave's phase k cs t at {:g} radians, below double "
        "precision for a wave that has not decayed by then; allowed t <= {:g} (1e10 / (k cs))",
        t, k_ * setup_.cs * t_eval, kMaxPhase / (k_ * setup_.cs)));
  const Eigen::VectorXcd solved = (A_solved_ * t_eval).exp() * X0_solved_;
  Eigen::VectorXcd X(X0_.size());
  for (std::size_t a = 0; a < solved_rows_.size(); ++a)
    X(solved_rows_[a]) = solved(Eigen::Index(a));
  for (std::size_t j : trace_) trace_solution(j, t_eval, X);
  if (!X.allFinite())
    throw ParameterError(fmt::format("dustywave: exp(A t) is not finite at t = {}", t));
  // The linear solution holds while each density perturbation is small against its background;
  // one as large as it would make the density negative (K = 0: the dust's grows as A k cs t).
  const auto refuse_nonlinear = [&](const char* field, std::complex<double> amplitude,
                                    double background) {
    if (std::abs(amplitude) >= background)
      throw ParameterError(fmt::format(
          "parameter --t: at t = {} the linear solution's {} perturbation is {:g} of its "
          "background, so the density would be negative: the linearisation holds only while "
          "it is << 1; give a smaller --t or --amp",
          t, field, std::abs(amplitude) / background));
  };
  refuse_nonlinear("rho_g", X(0), setup_.rho_g);
  for (std::size_t j = 0; j < species(); ++j)
    refuse_nonlinear("rho_d", X(rho_d_index(j)), setup_.rho_d[j]);
  return X;
}

void DustyWave::trace_solution(std::size_t j, double t, Eigen::VectorXcd& X) const {
  // dv_d/dt = r (v_g - v_d), r = K/rho_d, with v_g = sum_i a_i e^{lambda_i t}:
  // v_d = sum_i a_i r/(r + lambda_i) e^{lambda_i t} + (v_d(0) - sum_i a_i r/(r + lambda_i))
  // e^{-rt}, and d rho_d/dt = -i k rho_d v_d integrates each exponential, (e^{lambda t} -
  // 1)/lambda.
  const double r = setup_.K[j] / setup_.rho_d[j];
  const auto grown = [t](Complex lambda) {  // (e^{lambda t} - 1)/lambda, t where lambda t ~ 0
    const Complex lt = lambda * t;
    if (std::abs(lt) < 1e-8) return t * (1.0 + 0.5 * lt);
    return lt.real() < -745.0 ? -1.0 / lambda : (std::exp(lt) - 1.0) / lambda;
  };
  const auto decayed = [](Complex lt) { return lt.real() < -745.0 ? Complex(0.0) : std::exp(lt); };
  Complex v = 0.0, integral = 0.0, forced = 0.0;
  for (Eigen::Index i = 0; i < mode_rates_.size(); ++i) {
    const Complex amplitude = gas_velocity_modes_(i) * r / (r + mode_rates_(i));
    forced += amplitude;
    v += amplitude * decayed(mode_rates_(i) * t);
    integral += amplitude * grown(mode_rates_(i));
  }
  const Complex transient = X0_(v_d_index(j)) - forced;
  v += transient * decayed(Complex(-r * t));
  integral += transient * grown(Complex(-r));
  X(v_d_index(j)) = v;
  X(rho_d_index(j)) = X0_(rho_d_index(j)) - Complex(0.0, k_) * setup_.rho_d[j] * integral;
}

Eigen::VectorXcd DustyWave::frequencies() const {
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(A_, false);
  return Complex(0.0, 1.0) * solver.eigenvalues();
}

Table DustyWave::evaluate(double t, std::span<const double> x) const {
  Table table;
  evaluate_into(t, x, table);
  return table;
}

std::vector<std::string> DustyWave::column_names() const {
  const std::size_t n = species();
  std::vector<std::string> names = {"x", "rho_g", "v_g"};
  for (std::size_t j = 0; j < n; ++j) {
    names.push_back(species_column("rho_d", j, n));
    names.push_back(species_column("v_d", j, n));
  }
  if (setup_.adiabatic) names.push_back("u_g");
  return names;
}

void DustyWave::evaluate_into(double t, std::span<const double> x, Table& table) const {
  const Eigen::VectorXcd X = amplitudes(t);
  const std::size_t m = x.size(), n = species();
  // Reuse the table's storage when its shape already fits: fresh pages cost more than the
  // evaluation itself at 1e6 points.
  std::vector<std::string> names = column_names();
  if (table.names != names || table.rows() != m) {
    table = Table{};
    for (auto& name : names) table.add(std::move(name), m);
  }
  std::copy(x.begin(), x.end(), table.columns[0].begin());
  // Background and complex amplitude of each field, in column order after x.
  std::vector<double> background, re, im;
  auto field = [&](double f0, Complex a) {
    background.push_back(f0);
    re.push_back(a.real());
    im.push_back(a.imag());
  };
  field(setup_.rho_g, X(0));
  field(0.0, X(1));
  for (std::size_t j = 0; j < n; ++j) {
    field(setup_.rho_d[j], X(rho_d_index(j)));
    field(0.0, X(v_d_index(j)));
  }
  if (setup_.adiabatic) {
    // u = P/((gamma-1) rho): du = dP/((gamma-1) rho0) - u0 drho/rho0, P0 = rho0 cs^2/gamma.
    const double g = setup_.gamma, rg = setup_.rho_g;
    const double u0 = setup_.cs * setup_.cs / (g * (g - 1.0));
    field(u0, X(P_index()) / ((g - 1.0) * rg) - u0 * X(0) / rg);
  }
  std::vector<double*> out;
  for (std::size_t c = 1; c < table.columns.size(); ++c) out.push_back(table.columns[c].data());
  const std::size_t fields = out.size();
  for (std::size_t i = 0; i < m; ++i) {
    const double c = std::cos(k_ * x[i]), s = std::sin(k_ * x[i]);
    for (std::size_t f = 0; f < fields; ++f) out[f][i] = background[f] + (re[f] * c - im[f] * s);
  }
}

std::array<std::complex<double>, 3> dustywave_dispersion_roots(double rho_g, double rho_d,
                                                               double cs, double K, double k) {
  using C = std::complex<double>;
  const double rho = rho_g + rho_d;
  const double ts = rho_d * rho_g / (K * rho);  // Laibe & Price 2011 eq. (7)
  const double ct2 = cs * cs * rho_g / rho;     // modified sound speed squared, eq. (8)
  const double ck2 = cs * cs * k * k;
  // ts s^3 + s^2 + ts cs^2 k^2 s + ct^2 k^2 = 0, with omega = i s.
  const double coeff[4] = {ct2 * k * k, ts * ck2, 1.0, ts};
  double z[6];
  detail::gsl_errors_as_status();
  gsl_poly_complex_workspace* w = gsl_poly_complex_workspace_alloc(4);
  const int status = gsl_poly_complex_solve(coeff, 4, w, z);
  gsl_poly_complex_workspace_free(w);
  if (status != 0)
    throw std::runtime_error("dispersion relation: GSL polynomial solver failed: " +
                             detail::gsl_last_error());
  std::array<C, 3> roots;
  for (int r = 0; r < 3; ++r) {
    C s(z[2 * r], z[2 * r + 1]);
    // Newton polish in s: the companion matrix loses relative accuracy when ts k cs << 1.
    for (int it = 0; it < 4; ++it) {
      const C p = ((ts * s + 1.0) * s + ts * ck2) * s + ct2 * k * k;
      const C dp = (3.0 * ts * s + 2.0) * s + ts * ck2;
      if (std::abs(dp) == 0.0) break;
      s -= p / dp;
    }
    roots[r] = C(0.0, 1.0) * s;
  }
  return roots;
}

ProblemInfo dustywave_problem() {
  ProblemInfo p;
  p.name = "dustywave";
  p.summary = "linear sound wave in a gas with N dust species (two-fluid, exact exp(At))";
  p.params = {
      positive("rhog", "1", "density", "background gas density"),
      list(positive("rhod", "1", "density", "background dust density per species")),
      positive("cs", "1", "velocity", "gas sound speed (adiabatic: sqrt(gamma P/rho_g))"),
      choice("eos", "isothermal", {"isothermal", "adiabatic"}, "gas equation of state"),
      number("gamma", "1.6666666666666667", "", "adiabatic index", 1.0, 1e3, true, false),
      positive("L", "1", "length", "box length (wavelength for --mode 1)"),
      integer("mode", "1", "number of wavelengths in the box", 1, 1000000),
      number("amp", "1e-4", "", "relative density amplitude A (rho = rho0 (1 + A sin kx))", 0.0,
             1.0, false, true),
      number("vfac", "1", "", "velocity amplitude in units of A cs (v = vfac A cs sin kx)", -1e6,
             1e6),
  };
  for (auto& s : drag_param_specs("1000")) p.params.push_back(std::move(s));
  p.default_t = "0";
  p.default_x = "0:1:11";
  p.evaluate = [](const ParamValues& v, double t, const std::vector<double>& x) {
    DustyWaveSetup s;
    s.rho_g = v.number("rhog");
    const std::size_t n = species_count(v, {"rhod", "K", "tau"});
    s.rho_d = species_list(v, "rhod", n);
    s.K = drag_coefficients(v, s.rho_g, s.rho_d);
    s.cs = v.number("cs");
    s.adiabatic = v.choice("eos") == "adiabatic";
    if (s.adiabatic) s.gamma = v.number("gamma");  // an isothermal gas has none
    s.L = v.number("L");
    s.mode = int(v.integer("mode"));
    s.amp = v.number("amp");
    s.vfac = v.number("vfac");
    return DustyWave(s).evaluate(t, x);
  };
  return p;
}

}  // namespace multigrain::analytic
