// Barenblatt dust-diffusion solution (see diffusion.hpp).
#include "multigrain/analytic/diffusion.hpp"

#include <algorithm>
#include <cmath>

#include "multigrain/common/params.hpp"
#include "problems.hpp"

namespace multigrain::analytic {

void DiffusionSetup::validate() const {
  if (dim < 1 || dim > 3) throw ParameterError("parameter --dim must be 1, 2 or 3");
  if (!(eps0 > 0 && eps0 < 1)) throw ParameterError("parameter --eps must be in (0, 1)");
  if (!(rc > 0)) throw ParameterError("parameter --rc must be in (0, inf)");
  if (!(ts > 0)) throw ParameterError("parameter --ts must be in (0, inf)");
  if (!(cs > 0)) throw ParameterError("parameter --cs must be in (0, inf)");
}

DustDiffusion::DustDiffusion(DiffusionSetup setup) : setup_(setup) {
  setup_.validate();
  tau0_ = setup_.rc * setup_.rc / (4.0 * (setup_.dim + 2) * setup_.eps0);
}

double DustDiffusion::eps(double t, double r) const {
  const double nu = setup_.dim;
  const double ratio = tau0_ / (tau0_ + 0.5 * eta() * t);
  const double shape =
      1.0 - (r * r) / (setup_.rc * setup_.rc) * std::pow(ratio, 2.0 / (nu + 2.0));
  return setup_.eps0 * std::pow(ratio, nu / (nu + 2.0)) * std::max(shape, 0.0);
}

double DustDiffusion::front(double t) const {
  const double ratio = tau0_ / (tau0_ + 0.5 * eta() * t);
  return setup_.rc * std::pow(ratio, -1.0 / (setup_.dim + 2.0));
}

Table DustDiffusion::evaluate(double t, const std::vector<double>& x) const {
  Table table;
  table.add("x", x.size()) = x;
  auto& e = table.add("eps", x.size());
  for (std::size_t i = 0; i < x.size(); ++i) e[i] = eps(t, std::abs(x[i]));
  return table;
}

ProblemInfo diffusion_problem() {
  ProblemInfo p;
  p.name = "diffusion";
  p.summary = "dust diffusion, Barenblatt solution in 1, 2 or 3 dimensions (x = radius)";
  p.params = {
      integer("dim", "3", "number of dimensions", 1, 3),
      number("eps", "0.1", "", "central dust fraction eps0 at t = 0", 0.0, 1.0, true, true),
      positive("rc", "0.25", "length", "initial radius of the dusty region"),
      positive("ts", "0.1", "time", "stopping time t_s (constant)"),
      positive("cs", "1", "velocity", "sound speed"),
  };
  p.default_t = "0";
  p.default_x = "0:0.5:11";
  p.evaluate = [](const ParamValues& v, double t, const std::vector<double>& x) {
    DiffusionSetup s;
    s.dim = int(v.integer("dim"));
    s.eps0 = v.number("eps");
    s.rc = v.number("rc");
    s.ts = v.number("ts");
    s.cs = v.number("cs");
    return DustDiffusion(s).evaluate(t, x);
  };
  return p;
}

}  // namespace multigrain::analytic
