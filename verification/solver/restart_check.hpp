// The restart check shared by test_restart.cpp and test_restart_3d.cpp: run a scene, keep its
// checkpoint at a step, write and read it as `run --restart` does, continue from it, and
// compare the two final states value for value.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "multigrain/readers/multigrain_snapshot.hpp"
#include "multigrain/readers/readers.hpp"
#include "multigrain/scenes/scenes.hpp"
#include "multigrain/solver/run.hpp"

namespace restart_test {

using multigrain::solver::Snapshot;

inline void expect_restart_reproduces(const std::string& scene_name,
                                      const std::map<std::string, std::string>& params,
                                      long at_step) {
  const auto& scene = multigrain::scenes::find_scene(scene_name);
  const auto values = multigrain::ParamValues::parse(scene.params, params);
  const auto setup = scene.build(values);
  multigrain::solver::RunOptions options;
  options.tmax = setup.tmax;
  Snapshot checkpoint;
  options.on_checkpoint = [&](const Snapshot& c) {
    if (c.step == at_step) checkpoint = c;
  };
  const auto full = multigrain::solver::run(setup.physics, setup.state, options);
  ASSERT_GT(full.steps, at_step + 50) << "the run must go on past the checkpoint";
  ASSERT_EQ(checkpoint.step, at_step);
  // Through the file, as `run --restart` reads it.
  const auto path = std::filesystem::path(::testing::TempDir()) / (scene_name + "-checkpoint.h5");
  multigrain::readers::write_multigrain_hdf5(path, checkpoint,
                                             {scene_name, values.as_text(), "test"});
  const auto file = multigrain::readers::read_multigrain_hdf5(path);
  auto state = setup.state;  // as run --restart builds it
  multigrain::solver::take_checkpoint_particles(file.snapshot, state);
  multigrain::solver::RunOptions resumed_options;
  resumed_options.tmax = setup.tmax;
  resumed_options.resume = &file.snapshot;
  const auto resumed = multigrain::solver::run(setup.physics, state, resumed_options);
  EXPECT_EQ(resumed.steps, full.steps);
  EXPECT_EQ(multigrain::solver::first_difference(full.final, resumed.final), "") << scene_name;
  EXPECT_EQ(resumed.totals_initial.energy, full.totals_initial.energy);
  EXPECT_EQ(resumed.dt_min, full.dt_min);
}

}  // namespace restart_test
