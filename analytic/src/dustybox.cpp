// DUSTYBOX exact solution (see dustybox.hpp).
#include "multigrain/analytic/dustybox.hpp"

#include <cmath>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "multigrain/common/params.hpp"
#include "problems.hpp"

namespace multigrain::analytic {

void DustyBoxSetup::validate() const {
  if (!(rho_g > 0 && std::isfinite(rho_g)))
    throw ParameterError("parameter --rhog must be in (0, inf)");
  if (rho_d.empty() || rho_d.size() != K.size() || rho_d.size() != v_d.size())
    throw ParameterError("parameters --rhod, --K and --vd need one value per species");
  for (double r : rho_d)
    if (!(r > 0 && std::isfinite(r))) throw ParameterError("parameter --rhod must be in (0, inf)");
  for (double k : K)
    if (!(k >= 0 && std::isfinite(k))) throw ParameterError("parameter --K must be in [0, inf)");
}

DustyBox::DustyBox(DustyBoxSetup setup) : setup_(std::move(setup)) {
  setup_.validate();
  const int n = int(setup_.rho_d.size());
  M_ = Eigen::MatrixXd::Zero(n + 1, n + 1);
  v0_.resize(n + 1);
  v0_(0) = setup_.v_g;
  for (int j = 0; j < n; ++j) {
    const double K = setup_.K[j], rd = setup_.rho_d[j];
    M_(0, j + 1) += K / setup_.rho_g;
    M_(0, 0) -= K / setup_.rho_g;
    M_(j + 1, j + 1) = -K / rd;
    M_(j + 1, 0) = K / rd;
    v0_(j + 1) = setup_.v_d[j];
  }
}

Eigen::VectorXd DustyBox::velocities(double t) const {
  const Eigen::MatrixXd Mt = M_ * t;
  const Eigen::MatrixXd E = Mt.exp();
  return E * v0_;
}

double DustyBox::heat(double t) const {
  const Eigen::VectorXd v = velocities(t);
  auto kinetic = [&](const Eigen::VectorXd& u) {
    double e = 0.5 * setup_.rho_g * u(0) * u(0);
    for (std::size_t j = 0; j < setup_.rho_d.size(); ++j)
      e += 0.5 * setup_.rho_d[j] * u(int(j) + 1) * u(int(j) + 1);
    return e;
  };
  return kinetic(v0_) - kinetic(v);
}

Table DustyBox::evaluate(double t, const std::vector<double>& x) const {
  const Eigen::VectorXd v = velocities(t);
  const std::size_t m = x.size(), n = setup_.rho_d.size();
  Table table;
  table.add("x", m) = x;
  table.add("rho_g", m).assign(m, setup_.rho_g);
  table.add("v_g", m).assign(m, v(0));
  for (std::size_t j = 0; j < n; ++j) {
    table.add(species_column("rho_d", j, n), m).assign(m, setup_.rho_d[j]);
    table.add(species_column("v_d", j, n), m).assign(m, v(int(j) + 1));
  }
  return table;
}

ProblemInfo dustybox_problem() {
  ProblemInfo p;
  p.name = "dustybox";
  p.summary = "uniform gas + N dust species relaxing by drag (exact exp(Mt))";
  p.params = {
      positive("rhog", "1", "density", "gas density"),
      list(positive("rhod", "1", "density", "dust density per species")),
      number("vg", "0", "velocity", "initial gas velocity", -1e30, 1e30),
      list(number("vd", "1", "velocity", "initial dust velocity per species", -1e30, 1e30)),
  };
  for (auto& s : drag_param_specs("0.35")) p.params.push_back(std::move(s));
  p.default_t = "0:1:11";
  p.default_x = "0";
  p.evaluate = [](const ParamValues& v, double t, const std::vector<double>& x) {
    DustyBoxSetup s;
    s.rho_g = v.number("rhog");
    const std::size_t n = species_count(v, {"rhod", "vd", "K", "tau"});
    s.rho_d = species_list(v, "rhod", n);
    s.v_d = species_list(v, "vd", n);
    s.v_g = v.number("vg");
    s.K = drag_coefficients(v, s.rho_g, s.rho_d);
    return DustyBox(s).evaluate(t, x);
  };
  return p;
}

double kwok_relative_velocity(double w0, double t, double ts, double cs) {
  if (!(ts > 0) || !(cs > 0))
    throw ParameterError("kwok_relative_velocity: t_s and c_s must be positive");
  const double alpha = 9.0 * std::numbers::pi / (128.0 * cs * cs);
  const double Q = w0 / (1.0 + std::sqrt(1.0 + alpha * w0 * w0)) * std::exp(-t / ts);
  return 2.0 * Q / (1.0 - alpha * Q * Q);
}

}  // namespace multigrain::analytic
