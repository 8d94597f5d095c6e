add_library(multigrain_solver src/neighbours.cpp src/physics.cpp src/run.cpp src/snapshot.cpp
  src/lattice.cpp src/scenes.cpp src/memory.cpp)
add_library(multigrain::solver ALIAS multigrain_solver)
target_include_directories(multigrain_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(multigrain_solver
  PUBLIC multigrain::common OpenMP::OpenMP_CXX
  PRIVATE multigrain::analytic multigrain_flags fmt::fmt HDF5::HDF5)
