// Linear gas sound wave (see soundwave.hpp).
#include "multigrain/analytic/soundwave.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "multigrain/common/params.hpp"
#include "problems.hpp"

namespace multigrain::analytic {

void SoundWaveSetup::validate() const {
  if (!(rho > 0) || !(cs > 0) || !(L > 0) || mode < 1 || !(amp >= 0 && amp < 1))
    throw ParameterError(
        "soundwave: need --rhog > 0, --cs > 0, --L > 0, --mode >= 1 and --amp in [0, 1)");
  if (adiabatic && !(gamma > 1)) throw ParameterError("parameter --gamma must be in (1, inf)");
}

SoundWave::SoundWave(SoundWaveSetup setup)
    : setup_(setup), k_(2.0 * std::numbers::pi * setup.mode / setup.L) {
  setup_.validate();
}

Table SoundWave::evaluate(double t, const std::vector<double>& x) const {
  // The phase k (x - cs t) past ~1e10 radians is below double precision (t = 1e300 had
  // printed a wave at a phase that is only round-off).
  constexpr double kMaxPhase = 1e10;
  if (k_ * setup_.cs * t > kMaxPhase)
    throw ParameterError(fmt::format(
        "parameter --t: {} puts the wave's phase k cs t at {:g} radians, below double precision; "
        "allowed t <= {:g} (1e10 / (k cs))",
        t, k_ * setup_.cs * t, kMaxPhase / (k_ * setup_.cs)));
  const std::size_t m = x.size();
  Table table;
  table.add("x", m) = x;
  table.add("rho_g", m);
  table.add("v_g", m);
  if (setup_.adiabatic) table.add("u_g", m);
  const double g = setup_.gamma;
  const double u0 = setup_.cs * setup_.cs / (g * (g - 1.0));
  auto& rho_col = table.columns[1];
  auto& v_col = table.columns[2];
  for (std::size_t i = 0; i < m; ++i) {
    const double s = setup_.amp * std::sin(k_ * (x[i] - setup_.cs * t));
    rho_col[i] = setup_.rho * (1.0 + s);
    v_col[i] = setup_.cs * s;
    // Isentropic perturbation: du/u0 = (gamma - 1) drho/rho0.
    if (setup_.adiabatic) table.columns[3][i] = u0 * (1.0 + (g - 1.0) * s);
  }
  return table;
}

ProblemInfo soundwave_problem() {
  ProblemInfo p;
  p.name = "soundwave";
  p.summary = "linear right-going gas sound wave (isothermal or adiabatic)";
  p.params = {
      positive("rhog", "1", "density", "background gas density"),
      positive("cs", "1", "velocity", "sound speed"),
      choice("eos", "isothermal", {"isothermal", "adiabatic"}, "gas equation of state"),
      number("gamma", "1.6666666666666667", "", "adiabatic index", 1.0, 1e3, true, false),
      positive("L", "1", "length", "box length"),
      integer("mode", "1", "number of wavelengths in the box", 1, 1000000),
      number("amp", "1e-4", "", "relative density amplitude", 0.0, 1.0, false, true),
  };
  p.default_t = "0";
  p.default_x = "0:1:11";
  p.evaluate = [](const ParamValues& v, double t, const std::vector<double>& x) {
    SoundWaveSetup s;
    s.rho = v.number("rhog");
    s.cs = v.number("cs");
    s.adiabatic = v.choice("eos") == "adiabatic";
    if (s.adiabatic) s.gamma = v.number("gamma");  // an isothermal gas has none
    s.L = v.number("L");
    s.mode = int(v.integer("mode"));
    s.amp = v.number("amp");
    return SoundWave(s).evaluate(t, x);
  };
  return p;
}

}  // namespace multigrain::analytic
