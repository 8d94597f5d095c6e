# Scenes: set-ups with built-in defaults and their analytic errors; the one layer that joins
# the SPH library and the analytic library.
add_library(multigrain_scenes src/scene_params.cpp src/scene_placement.cpp src/drag_models.cpp
  src/comparisons.cpp src/gas_scenes.cpp src/diffusion.cpp
  src/dust_scenes.cpp src/dustyshock_scene.cpp src/settling_scene.cpp src/registry.cpp
  src/lattice_density.cpp src/steady_shock_scene.cpp src/settling_diagnostics.cpp)
add_library(multigrain::scenes ALIAS multigrain_scenes)
target_include_directories(multigrain_scenes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_scenes
  PUBLIC multigrain::solver multigrain::analytic
  PRIVATE $<BUILD_INTERFACE:multigrain_flags> fmt::fmt)
