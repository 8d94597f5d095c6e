// `multigrain check <problem> FILE...`: another code's snapshot (Phantom's native or HDF5
// dumps) or our own, against the same exact solution and in the same norms as `run`. The time
// and what physical parameters the file carries come from it; the rest are given or default,
// and the JSON says which came from where.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "multigrain/common/atomic_file.hpp"
#include "multigrain/readers/readers.hpp"
#include "multigrain/scenes/scenes.hpp"
#include "multigrain/solver/lattice.hpp"

namespace multigrain::cli {
namespace {

using nlohmann::json;

struct CheckCliOptions {
  std::map<std::string, std::string> params;
  std::vector<std::string> files;
  std::string format = "auto", json;
};

double header_value(const readers::SnapshotFile& f, const std::string& tag, double fallback) {
  const auto it = f.header.find(tag);
  return it == f.header.end() || it->second.empty() ? fallback : it->second.front();
}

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

/// Parameters a Phantom dump carries for a problem (its header has no drag settings: K, t_s
/// and the initial states of the shock tubes must be given, or take our defaults, which are
/// Phantom's), and the frame shift that puts its wave in ours: Phantom's DUSTYWAVE starts as
/// A sin(k(x - xmin)) on [xmin, xmax], ours as A sin(k x) on [0, L). Sources for the JSON's
/// param_sources go into `how` where a value is derived rather than read.
std::map<std::string, std::string> phantom_params(const std::string& problem,
                                                  const readers::SnapshotFile& f, double& x_shift,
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

/// Phantom's settling column in our code units and axes: z (ours, in H) from y (Phantom's
/// vertical, in udist), time in 1/Omega from utime; x and y stay horizontal.
void phantom_settling_frame(solver::Snapshot& s, const readers::SnapshotFile& f,
                            const ParamValues& values, std::map<std::string, double>& frame) {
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

/// Phantom's 3D column in our frame, as our scene's parameters: its box width in H, and its
/// lattice when the particle count is that of Phantom's dustsettle column n across (n x rows x
/// 24, scenes' --column phantom), else our layers with n from the midplane spacing h/hfact.
struct PhantomColumn {
  std::map<std::string, std::string> params, notes;
};
PhantomColumn phantom_column_geometry(const solver::Snapshot& s, const readers::SnapshotFile& f,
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

json totals_json(const solver::Snapshot& s, const readers::SnapshotFile& f) {
  const auto set_totals = [&](const auto& set) {
    double mass = 0;
    std::array<double, 3> momentum{};
    for (std::size_t a = 0; a < set.m.size(); ++a) {
      mass += set.m[a];
      for (int d = 0; d < s.dim; ++d) momentum[std::size_t(d)] += set.m[a] * set.v[d][a];
    }
    return json{{"mass", mass},
                {"momentum", std::vector<double>(momentum.begin(), momentum.begin() + s.dim)}};
  };
  json t;
  t["gas"] = set_totals(s);
  for (std::size_t j = 0; j < s.dust_phases.size(); ++j)
    t["dust" + std::to_string(j + 1)] = set_totals(s.dust_phases[j]);
  if (!s.eps.empty()) {
    json dust = json::array();
    for (const auto& eps : s.eps) {
      double m = 0;
      for (std::size_t a = 0; a < eps.size(); ++a) m += s.m[a] * eps[a];
      dust.push_back(m);
    }
    t["dust_mass"] = dust;  // per one-fluid species: sum of m eps_j
    if (f.header.contains("mdust_in")) t["header_mdust_in"] = f.header.at("mdust_in");
  }
  return t;
}

json check_file(const scenes::SceneInfo& scene, const std::map<std::string, std::string>& given,
                const std::string& path, const std::string& format) {
  readers::SnapshotFile file = readers::read_snapshot(path, format);
  // A time the exact solution cannot be evaluated at is the file's fault, said as such.
  if (!std::isfinite(file.snapshot.t) || file.snapshot.t < 0)
    throw std::runtime_error(
        fmt::format("{}: its time t = {} is not finite and >= 0", path, file.snapshot.t));
  if (file.snapshot.size() == 0 && file.snapshot.dust_phases.empty())
    throw std::runtime_error(fmt::format("{}: no particles to compare", path));
  std::map<std::string, std::string> params, sources, derived;
  double x_shift = 0.0;
  if (file.format == "multigrain" || file.format == "csv") {
    if (!file.scene.empty() && file.scene != scene.name)
      throw ParameterError(
          fmt::format("{} was written by scene '{}', not '{}'", path, file.scene, scene.name));
    // The file holds every value of its run, defaults too; a default taken as given would
    // clash with a parameter that excludes it (--sizes beside the default --smin) and turn a
    // scene's "was it given" choices, so only the values that differ from the default count.
    for (const auto& [k, v] : file.params)
      if (std::any_of(scene.params.begin(), scene.params.end(),
                      [&](const ParamSpec& s) { return s.name == k && s.default_value != v; }))
        params[k] = v;
  } else {
    params = phantom_params(scene.name, file, x_shift, derived);
  }
  for (auto& [k, v] : params) sources[k] = derived.contains(k) ? derived[k] : "file";
  // A value the file gives is the file's fault, not the command line's: named as such (exit 1).
  for (const auto& [k, v] : params) try {
      static_cast<void>(ParamValues::parse(scene.params, {{k, v}}));
    } catch (const ParameterError& e) {
      throw std::runtime_error(fmt::format("{}: the file's value of {} ('{}', {}) is refused: {}",
                                           path, k, v, sources[k], e.what()));
    }
  const auto has_param = [&](const std::string& name) {
    return std::any_of(scene.params.begin(), scene.params.end(),
                       [&](const ParamSpec& s) { return s.name == name; });
  };
  if (file.snapshot.t > 0 && has_param("tmax")) {
    params["tmax"] = fmt::format("{}", file.snapshot.t);
    sources["tmax"] = "file (time)";
  }
  // The settling column's relaxation only prepares a run's initial state, which check does not
  // run (a 3D column at the default resolution would be relaxed for nothing).
  if (has_param("relax")) {
    params["relax"] = "0";
    sources["relax"] = "check (no run)";
  }
  for (const auto& [k, v] : given) {
    params[k] = v;
    sources[k] = "given";
  }
  ParamValues values = ParamValues::parse(scene.params, params);
  solver::Snapshot snap = file.snapshot;
  std::map<std::string, double> frame_scales;
  if (scene.name == "settling" && file.format.starts_with("phantom")) {
    phantom_settling_frame(snap, file, values, frame_scales);
    // The column's width and midplane resolution from the dump: our scene's default 200 across
    // is a 1D count (4e7 particles in 3D, 80 GB, built only to be compared against), and its
    // particles set where the dust top parts a layer, which a column unlike the file's misplaces.
    if (values.integer("dim") == 3 && file.box_known) {
      const PhantomColumn column =
          phantom_column_geometry(snap, file, frame_scales, values.number("zmax"), path);
      for (const auto& [name, value] : column.params)
        if (!given.contains(name)) {
          params[name] = value;
          sources[name] = column.notes.at(name);
        }
      values = ParamValues::parse(scene.params, params);
    }
  }
  for (const auto& spec : scene.params)
    if (!sources.contains(spec.name)) sources[spec.name] = "default";
  const scenes::SceneSetup setup = scene.build(values);
  if (x_shift != 0.0) {
    // Into our frame; positions wrapped into [0, L).
    const double L = values.number("L");
    const auto shift = [&](std::vector<double>& x) {
      for (double& v : x) v = std::fmod(std::fmod(v + x_shift, L) + L, L);
    };
    shift(snap.x[0]);
    for (auto& ph : snap.dust_phases) shift(ph.x[0]);
  }
  if (snap.dim != setup.physics.dim && snap.dim != 3)
    throw ParameterError(fmt::format("{} is {}D; the problem was set up in {}D (--dim)", path,
                                     snap.dim, setup.physics.dim));
  if (snap.dust_phases.size() != setup.state.dust_phases.size())
    throw ParameterError(fmt::format(
        "{} holds {} two-fluid dust phase(s) but the problem has {} (--species, per-phase lists)",
        path, snap.dust_phases.size(), setup.state.dust_phases.size()));
  if (!setup.state.u.empty() && snap.u.empty())
    throw ParameterError(fmt::format(
        "{} holds no internal energy (an isothermal run?) but problem '{}' is adiabatic here", path,
        scene.name));
  if (snap.eps.size() != setup.state.eps.size())
    throw ParameterError(fmt::format("{} holds {} one-fluid dust species but the problem has {}",
                                     path, snap.eps.size(), setup.state.eps.size()));
  json j;
  j["file"] = path;
  j["format"] = file.format;
  j["t"] = snap.t;
  j["particles"] = file.counts;
  nlohmann::json p = json::object();
  for (const auto& [k, v] : values.as_text()) p[k] = v;
  j["params"] = p;
  j["param_sources"] = sources;
  j["frame"] = {
      {"x_shift", x_shift},
      {"note", x_shift != 0.0 ? "x + x_shift, wrapped into [0, L): the file's wave starts "
                                "at xmin, ours at 0"
                              : "as in the file"}};
  for (const auto& [k, v] : frame_scales) j["frame"][k] = v;
  if (!frame_scales.empty())
    j["frame"]["note"] = "Phantom's y (vertical) is our z, lengths in H, time in 1/Omega";
  j["notes"] = file.notes;
  json errors = json::object();
  const auto norms = setup.errors(snap);
  // An empty set or a non-finite norm is never agreement (0 points would print 0.0 errors).
  if (norms.empty())
    throw std::runtime_error(
        fmt::format("{}: nothing in it could be compared with '{}'", path, scene.name));
  for (const auto& [name, n] : norms) {
    if (n.count == 0)
      throw std::runtime_error(fmt::format(
          "{}: no particle could be compared in field {} (0 points: unknown particle types, or "
          "none inside the compared region)",
          path, name));
    if (!std::isfinite(n.L1) || !std::isfinite(n.L2) || !std::isfinite(n.Linf))
      throw std::runtime_error(fmt::format(
          "{}: the error of {} is not finite (L1 {}, Linf {}): a non-finite value in the file "
          "or its exact solution",
          path, name, n.L1, n.Linf));
    errors[name] = {{"L1", n.L1}, {"L2", n.L2}, {"Linf", n.Linf}, {"points", n.count}};
    if (n.offset != 0.0) errors[name]["offset"] = n.offset;  // reported, not silently removed
  }
  j["errors"] = errors;
  if (setup.extra_results)
    for (const auto& [name, list] : setup.extra_results(snap)) j[name] = list;
  j["totals"] = totals_json(file.snapshot, file);
  return j;
}

void check_command(const scenes::SceneInfo& scene, const CLI::App& sub, const CheckCliOptions& o) {
  const auto given = given_text(sub, o.params);
  ParamValues::parse(scene.params, given);  // bad parameters before reading any file
  check_output_path("json", o.json);
  for (const auto& file : o.files) check_distinct_paths({{"json", o.json}, {"files", file}});
  json out;
  out["problem"] = scene.name;
  out["snapshots"] = json::array();
  for (const auto& file : o.files)
    out["snapshots"].push_back(check_file(scene, given, file, o.format));
  const std::string text = json_text(out, 2);
  if (o.json.empty())
    std::cout << text;
  else
    write_text_atomically(o.json, text);
}

}  // namespace

nlohmann::json check_snapshot(const std::string& problem,
                              const std::map<std::string, std::string>& given,
                              const std::string& path, const std::string& format) {
  const scenes::SceneInfo& scene = scenes::find_scene(problem);
  ParamValues::parse(scene.params, given);
  return check_file(scene, given, path, format);
}

void add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check",
      "compare snapshots of any code (Phantom native or HDF5, multigrain) with an exact "
      "solution, in the norms of run");
  cmd->require_subcommand(1);
  for (const auto& scene : scenes::scenes()) {
    auto* sub = cmd->add_subcommand(scene.name, scene.summary);
    auto opts = std::make_shared<CheckCliOptions>();
    add_param_options(*sub, scene.params, opts->params);
    sub->add_option("files", opts->files, "snapshot files")->required();
    sub->add_option("--format", opts->format,
                    "auto (by content; .csv by name), phantom, phantom-h5, multigrain or csv")
        ->capture_default_str();
    sub->add_option("--json", opts->json, "write the JSON here instead of stdout");
    sub->callback([&scene, sub, opts] { check_command(scene, *sub, *opts); });
  }
}

}  // namespace multigrain::cli
