// `multigrain report`: the validation report. A short table of analytic reference results,
// each computed by the analytic library on built-in defaults, then every SPH scene run on its
// defaults against its exact solution, with run time and conservation.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "commands.hpp"
#include "multigrain/analytic/diffusion.hpp"
#include "multigrain/analytic/dustybox.hpp"
#include "multigrain/analytic/dustywave.hpp"
#include "multigrain/analytic/problem.hpp"
#include "multigrain/scenes/scenes.hpp"

namespace multigrain::cli {
namespace {

void print_analytic_summary() {
  fmt::print("multigrain analytic reference results (built-in defaults)\n\n");
  fmt::print("{:<46} {:>24} {:>24}\n", "quantity", "value", "check");

  // DUSTYWAVE, K = 1000: eigenvalues of exp(At) against the roots of the dispersion relation.
  analytic::DustyWave wave{analytic::DustyWaveSetup{}};
  const auto roots = analytic::dustywave_dispersion_roots(1, 1, 1, 1000, wave.wavenumber());
  for (const auto& r : roots)
    fmt::print("{:<46} {:>24} {:>24}\n", "dustywave K=1000: root of dispersion (8)",
               fmt::format("{:.6f}{:+.6e}i", r.real(), r.imag()), "");
  const auto omega = wave.frequencies();
  double worst = 0;
  for (const auto& r : roots) {
    double best = INFINITY;
    for (Eigen::Index i = 0; i < omega.size(); ++i)
      best = std::min(best, std::abs(omega(i) - r) / std::abs(r));
    worst = std::max(worst, best);
  }
  fmt::print("{:<46} {:>24.3e} {:>24}\n", "dustywave: max rel. |eig(A) - root|", worst,
             worst < 1e-9 ? "ok (< 1e-9)" : "FAIL");

  // DUSTYBOX (Phantom's case): exact delta v = exp(-2 K t).
  analytic::DustyBox box{analytic::DustyBoxSetup{}};
  const auto v = box.velocities(1.0);
  const double dv = v(1) - v(0);
  fmt::print("{:<46} {:>24.17g} {:>24}\n", "dustybox K=0.35: v_d - v_g at t=1", dv,
             std::abs(dv - std::exp(-0.7)) < 1e-12 ? "ok (= e^-0.7)" : "FAIL");

  // Dust diffusion: front radius at t = 10 (3D).
  analytic::DustDiffusion diff{analytic::DiffusionSetup{}};
  fmt::print("{:<46} {:>24.17g} {:>24}\n", "diffusion 3D: support radius at t=10", diff.front(10.0),
             "");
  fmt::print("{:<46} {:>24.17g} {:>24}\n", "diffusion 3D: eps(r=0) at t=10", diff.eps(10.0, 0.0),
             "");

  // Every registered problem on its defaults: the state at the middle default point, timed.
  fmt::print("\nevery problem on built-in defaults (multigrain analytic <problem>):\n");
  for (const auto& problem : analytic::problems()) {
    const ParamValues values = ParamValues::parse(problem.params, {});
    const auto ts = parse_number_list(problem.default_t, "--t");
    const auto xs = parse_number_list(problem.default_x, "--x");
    const auto start = std::chrono::steady_clock::now();
    const Table table = problem.evaluate(values, ts.back(), xs);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t row = table.rows() / 2;
    std::string cells;
    for (std::size_t c = 0; c < table.names.size() && c < 7; ++c)
      cells += fmt::format("{}{}={:.6g}", c ? " " : "", table.names[c], table.columns[c][row]);
    if (table.names.size() > 7) cells += fmt::format(" (+{} columns)", table.names.size() - 7);
    fmt::print("  {:<16} t={:<6g} {:>8.3f} s  {}\n", problem.name, ts.back(), seconds, cells);
  }
}

/// Every scene on its defaults: error norms against its exact solution, speed, conservation.
void print_scene_summary() {
  fmt::print("\nevery SPH scene on built-in defaults (multigrain run <scene>):\n");
  fmt::print("  {:<14} {:>9} {:>7} {:>8} {:>12}  {}\n", "scene", "particles", "steps", "wall s",
             "s/part-step", "errors (L1 / Linf) and conservation");
  for (const auto& scene : scenes::scenes()) {
    const scenes::SceneSetup setup = scene.build(ParamValues::parse(scene.params, {}));
    solver::RunOptions options;
    options.tmax = setup.tmax;
    const solver::RunResult r = solver::run(setup.physics, setup.state, options);
    std::string cells;
    if (setup.errors)
      for (const auto& [name, n] : setup.errors(r.final))
        if (n.count > 0) cells += fmt::format("{}={:.2e}/{:.2e} ", name, n.L1, n.Linf);
    const auto& a = r.totals_initial;
    const auto& b = r.totals_final;
    cells += fmt::format("mass={:.1e}", std::abs(b.mass - a.mass) / a.mass);
    for (std::size_t j = 0; j < a.dust_mass.size(); ++j)
      cells += fmt::format(" dust{}={:.1e}", j + 1,
                           std::abs(b.dust_mass[j] - a.dust_mass[j]) / a.dust_mass[j]);
    const double per =
        r.steps > 0 ? r.wall_seconds / (double(r.steps) * double(r.final.size())) : 0.0;
    fmt::print("  {:<14} {:>9} {:>7} {:>8.2f} {:>12.3e}  {}\n", scene.name, r.final.size(), r.steps,
               r.wall_seconds, per, cells);
  }
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("report", "validation report (tables of results)");
  cmd->callback([] {
    print_analytic_summary();
    print_scene_summary();
  });
}

}  // namespace multigrain::cli
