// Long studies (CTest label `long`): higher-resolution convergence that CI's default set skips.
#include <gtest/gtest.h>

#include <cmath>

#include "multigrain/solver/scenes.hpp"

using namespace multigrain::solver;

TEST(LongSoundWave1D, VelocityConvergesAtSecondOrderTo1024) {
  std::vector<double> errs;
  for (int n : {128, 256, 512, 1024}) {
    const SceneSetup s = build_scene("soundwave", {{"n", std::to_string(n)}, {"htol", "1e-12"}});
    RunOptions opt;
    opt.tmax = s.tmax;
    const auto r = run(s.physics, s.state, opt);
    errs.push_back(s.errors(r.final).at("v_g").L1);
    std::printf("n=%d L1(v)=%.4e\n", n, errs.back());
  }
  for (std::size_t i = 1; i < errs.size(); ++i) EXPECT_GT(std::log2(errs[i - 1] / errs[i]), 1.7);
}

TEST(LongHydrostaticColumn, ThreeDimensionalColumnStaysInEquilibriumFor10Orbits) {
  // 36 x 36 across a 3H-wide periodic box, open z to 2H; errors for |z| < 1H.
  const SceneSetup s = build_scene("settling-gas", {{"n", "36"}, {"Lxy", "3"}, {"zmax", "2"}, {"zcheck", "1"}});
  RunOptions opt;
  opt.tmax = s.tmax;
  const auto r = run(s.physics, s.state, opt);
  const auto e = s.errors(r.final);
  std::printf("%zu particles: L1(rho) %.3e, max |v| %.3e, %.1f s\n", r.final.size(),
              e.at("rho_g").L1, e.at("v_g").Linf, r.wall_seconds);
  EXPECT_LT(e.at("rho_g").L1, 0.02);
  EXPECT_LT(e.at("v_g").Linf, 0.05);
}
