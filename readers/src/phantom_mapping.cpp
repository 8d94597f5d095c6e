// What a Phantom dump means in our terms: the scene parameters its header and particles
// carry, and the frame and units of its settling column.
#include "multigrain/readers/phantom_mapping.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "multigrain/solver/lattice.hpp"

namespace multigrain::readers {
namespace {

double set_mass(const std::vector<double>& m) {
  double total = 0;
  for (double v : m) total += v;
  return total;
}

/// Mean x velocity of a set weighted by mass (its x momentum over its mass).
double mean_vx(const std::vector<double>& m, const std::vector<double>& vx) {
  double p = 0;
  for (std::size_t a = 0; a < m.size(); ++a) p += m[a] * vx[a];
  return p / set_mass(m);
}

}  // namespace

double header_value(const SnapshotFile& f, const std::string& tag, double fallback) {
  const auto it = f.header.find(tag);
  return it == f.header.end() || it->second.empty() ? fallback : it->second.front();
}

std::map<std::string, std::string> phantom_params(const std::string& problem, const SnapshotFile& f,
                                                  double& x_shift,
                                                  std::map<std::string, std::string>& how) {
  std::map<std::string, std::string> p;
  const auto number = [](double v) { return fmt::format("{}", v); };
  const bool adiabatic = header_value(f, "ieos", 0) == 2;
  const bool isothermal = header_value(f, "ieos", 0) == 1;
  // Phantom's isothermal sound speed: c_s^2 = polyk = (2/3) RK2 (readwrite_dumps_common's
  // read_headeropts_eos).
  const double polyk = 2.0 / 3.0 * header_value(f, "RK2", 0);
  const auto isothermal_cs = [&] {
    if (isothermal && polyk > 0) {
      p["cs"] = number(std::sqrt(polyk));
      how["cs"] = "file (sqrt(2/3 RK2), Phantom's polyk)";
    }
  };
  const auto& s = f.snapshot;
  const double gas_mass = set_mass(s.m);
  double dust_mass = 0;
  for (const auto& phase : s.dust_phases) dust_mass += set_mass(phase.m);
  const double mdust = header_value(f, "mdust_in", 0), mtot = header_value(f, "mtot_in", 0);
  if (problem == "dustywave" || problem == "soundwave") {
    p["dim"] = "3";
    p["eos"] = adiabatic ? "adiabatic" : "isothermal";
    if (adiabatic) {
      p["gamma"] = number(header_value(f, "gamma", 5.0 / 3.0));
      // The adiabatic sound speed of the background, from the mean gas u (c_s^2 = gamma
      // (gamma - 1) u, Phantom's setup_wave).
      double mean_u = 0;
      for (double u : f.snapshot.u) mean_u += u;
      if (!f.snapshot.u.empty()) {
        mean_u /= double(f.snapshot.u.size());
        const double g = header_value(f, "gamma", 5.0 / 3.0);
        p["cs"] = number(std::sqrt(g * (g - 1) * mean_u));
        how["cs"] = "file (sqrt(gamma (gamma - 1) <u>), the background's adiabatic c_s)";
      }
    }
    isothermal_cs();
    if (f.box_known) {
      p["L"] = number(f.hi[0] - f.lo[0]);
      x_shift = -f.lo[0];
    }
    const double rho0 = header_value(f, "rhozero", 0);
    if (rho0 > 0) p["rhog"] = number(rho0);
    // The dust-to-gas ratio from the header's masses: mdust_in/(mtot_in - mdust_in).
    if (problem == "dustywave" && mdust > 0 && mtot > mdust && rho0 > 0)
      p["rhod"] = number(rho0 * mdust / (mtot - mdust));
  }
  if (problem == "dustybox" && f.box_known && gas_mass > 0) {
    // Phantom's setup_dustybox: uniform gas and dust phases filling the periodic box, so each
    // density is the set's mass over the box volume.
    p["dim"] = "3";
    const double volume = (f.hi[0] - f.lo[0]) * (f.hi[1] - f.lo[1]) * (f.hi[2] - f.lo[2]);
    p["rhog"] = number(gas_mass / volume);
    how["rhog"] = "file (gas mass / box volume)";
    std::vector<double> rhod, vd;
    for (const auto& phase : s.dust_phases) rhod.push_back(set_mass(phase.m) / volume);
    if (!rhod.empty()) {
      p["rhod"] = fmt::format("{}", fmt::join(rhod, ","));
      how["rhod"] = "file (each dust type's mass / box volume)";
    }
    if (s.t == 0.0 && !s.dust_phases.empty()) {
      p["vg"] = number(mean_vx(s.m, s.v[0]));
      for (const auto& phase : s.dust_phases) vd.push_back(mean_vx(phase.m, phase.v[0]));
      p["vd"] = fmt::format("{}", fmt::join(vd, ","));
      how["vg"] = how["vd"] = "file (mean velocities at t = 0)";
    } else if (dust_mass > 0 && f.header.contains("totmom_in")) {
      // Later dumps: Phantom's setup starts the gas at rest and every dust phase at one
      // velocity, so the initial momentum (|P| in the header, its sign from the particles',
      // which drag conserves) over the dust mass is that velocity.
      double px = gas_mass * mean_vx(s.m, s.v[0]);
      for (const auto& phase : s.dust_phases)
        px += set_mass(phase.m) * mean_vx(phase.m, phase.v[0]);
      p["vg"] = "0";
      p["vd"] = number(std::copysign(header_value(f, "totmom_in", 0), px) / dust_mass);
      how["vg"] = "file (Phantom's setup_dustybox starts the gas at rest)";
      how["vd"] =
          "file (totmom_in / dust mass: every phase starts at one velocity, as Phantom's "
          "setup_dustybox)";
    }
    isothermal_cs();
  }
  if (problem == "sod" || problem == "dustyshock") {
    // Phantom's setup_shock: the interface at x = 0 (xshock = (xleft + xright)/2 with its
    // default xleft = -0.5, xright = 0.5), ours at 0 too; its boundary particles lie outside
    // |x| < 0.5, where we do not compare. The states themselves are not in the dump.
    if (f.header.contains("gamma")) p["gamma"] = number(header_value(f, "gamma", 5.0 / 3.0));
    if (problem == "dustyshock") {
      if (mdust > 0 && mtot > mdust) {
        p["dtg"] = number(mdust / (mtot - mdust));
        how["dtg"] = "file (mdust_in / (mtot_in - mdust_in))";
      } else if (dust_mass > 0 && gas_mass > 0) {
        p["dtg"] = number(dust_mass / gas_mass);
        how["dtg"] = "file (dust mass / gas mass)";
      }
    }
  }
  if (problem == "diffusion") {
    // Phantom's dustydiffuse: a box centred on the dusty region, as ours.
    p["dim"] = "3";
    if (f.box_known) p["L"] = number(f.hi[0] - f.lo[0]);
    if (!s.eps.empty()) p["species"] = number(double(s.eps.size()));
    isothermal_cs();
  }
  if (problem == "settling") {
    // Phantom's dustsettle: code units udist, umass, utime (cgs); y is the vertical axis. The
    // disc's R and H/R are not in the dump (give --R, --HR if not 50 au and 0.05); the rest
    // is. Sizes to µm, densities to g/cm^3, the dust-to-gas ratio per species from mdust_in.
    p["dim"] = "3";
    const double udist = header_value(f, "udist", 1.0), umass = header_value(f, "umass", 1.0);
    const double udens = umass / (udist * udist * udist);
    if (header_value(f, "rhozero", 0) > 0)
      p["rhog0"] = number(header_value(f, "rhozero", 0) * udens);
    const auto sizes = f.header.find("grainsize"), dens = f.header.find("graindens"),
               mdust_list = f.header.find("mdust_in");
    if (sizes != f.header.end() && !sizes->second.empty()) {
      std::vector<double> um;
      for (double size : sizes->second) um.push_back(size * udist / 1e-4);
      p["sizes"] = fmt::format("{}", fmt::join(um, ","));
    }
    if (dens != f.header.end() && !dens->second.empty()) {
      for (double d : dens->second)
        if (d != dens->second.front())
          throw ParameterError(
              "the dump's grain densities differ between species; the settling "
              "reference takes one (--rhograin)");
      p["rhograin"] = number(dens->second.front() * udens);
    }
    if (mdust_list != f.header.end() && mtot > 0) {
      double dust = 0;
      for (double m : mdust_list->second) dust += m;
      std::vector<double> ratio;
      for (double m : mdust_list->second) ratio.push_back(m / (mtot - dust));
      p["dtg"] = fmt::format("{}", fmt::join(ratio, ","));
    }
  }
  return p;
}

void phantom_settling_frame(solver::Snapshot& s, const SnapshotFile& f, const ParamValues& values,
                            std::map<std::string, double>& frame) {
  const double au = 1.495978707e13, gm_sun = 1.3271244e26;  // as the analytic library
  const double R = values.number("R") * au, H = values.number("HR") * R;
  const double omega = std::sqrt(values.number("mstar") * gm_sun / (R * R * R));
  const double udist = header_value(f, "udist", 1.0), utime = header_value(f, "utime", 1.0);
  std::swap(s.x[1], s.x[2]);
  std::swap(s.v[1], s.v[2]);
  for (int d = 0; d < 3; ++d)
    for (double& x : s.x[d]) x *= udist / H;
  // h and rho too: a spacing (m/rho)^(1/3) is read in H like the heights it divides (the front's
  // error in spacings was in udist, 4x too many for Phantom's 10 au unit).
  const double volume_per_udist3 = std::pow(udist / H, 3);
  for (double& h : s.h) h *= udist / H;
  for (double& rho : s.rho) rho /= volume_per_udist3;
  s.t *= utime * omega;
  frame["length_unit_H_per_udist"] = udist / H;
  frame["time_unit_per_utime"] = utime * omega;
}

PhantomColumn phantom_column_geometry(const solver::Snapshot& s, const SnapshotFile& f,
                                      const std::map<std::string, double>& frame, double zmax,
                                      const std::string& path) {
  const double to_H = frame.at("length_unit_H_per_udist");
  const double Lxy = (f.hi[0] - f.lo[0]) * to_H, hfact = header_value(f, "hfact", 1.2);
  if (!(Lxy > 0) || !std::isfinite(Lxy) || s.h.empty())
    throw std::runtime_error(
        fmt::format("{}: a settling column {} H wide (header xmax - xmin) with {} gas particles",
                    path, Lxy, s.h.size()));
  PhantomColumn c;
  c.params["Lxy"] = fmt::format("{}", Lxy);
  c.notes["Lxy"] = "file (box width in H)";
  for (int n = 8; n <= 2000; ++n) {
    if (solver::phantom_column_size(Lxy, n, zmax) == s.size()) {
      c.params["n"] = std::to_string(n);
      c.params["column"] = "phantom";
      c.params["zgas"] = fmt::format("{}", zmax);
      c.notes["n"] = "file (its particle count is Phantom's column n across)";
      c.notes["column"] = "file (Phantom's dustsettle lattice)";
      c.notes["zgas"] = "file (Phantom's gas ends at the dust top)";
      return c;
    }
  }
  const double h_min = *std::min_element(s.h.begin(), s.h.end());  // in H (the frame's)
  c.params["n"] = fmt::format("{}", std::max(8.0, std::round(Lxy / (h_min / hfact))));
  c.notes["n"] = "file (box width over the midplane spacing h/hfact)";
  return c;
}

}  // namespace multigrain::readers
