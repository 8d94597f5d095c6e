// Long studies (CTest label `long`): higher-resolution convergence that CI's default set skips.
#include <gtest/gtest.h>

#include <cmath>

#include "multigrain/scenes/scenes.hpp"

using namespace multigrain::solver;
using namespace multigrain::scenes;

TEST(LongSoundWave1D, VelocityConvergesAtSecondOrderTo512) {
  std::vector<double> errs;
  for (int n : {128, 256, 512}) {
    const SceneSetup s = build_scene("soundwave", {{"n", std::to_string(n)}, {"htol", "1e-12"}});
    RunOptions opt;
    opt.tmax = s.tmax;
    const auto r = run(s.physics, s.state, opt);
    errs.push_back(s.errors(r.final).at("v_g").L1);
    std::printf("n=%d L1(v)=%.4e\n", n, errs.back());
  }
  for (std::size_t i = 1; i < errs.size(); ++i) EXPECT_GT(std::log2(errs[i - 1] / errs[i]), 1.7);
}
