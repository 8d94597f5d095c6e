# The SPH library: sets, lists, pair physics, passes, integrators and the solver that orders
# them. It depends on multigrain::common only (never on the analytic library).
add_library(multigrain_solver src/lists/neighbour_list.cpp src/lists/cross_list.cpp
  src/physics.cpp src/solver.cpp src/run.cpp src/snapshot.cpp src/lattice.cpp src/memory.cpp)
add_library(multigrain::solver ALIAS multigrain_solver)
target_include_directories(multigrain_solver PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_solver
  PUBLIC multigrain::common OpenMP::OpenMP_CXX fmt::fmt
  PRIVATE $<BUILD_INTERFACE:multigrain_flags>)
