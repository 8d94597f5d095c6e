add_library(multigrain_analytic
  src/registry.cpp
  src/dustywave.cpp
  src/dustybox.cpp
  src/soundwave.cpp
  src/diffusion.cpp
  src/riemann.cpp
  src/dustyshock.cpp
  src/dustyshock_drag.cpp
  src/settling_front.cpp
  src/settling.cpp
  src/settling_mixture.cpp
  src/gsl_errors.cpp
)
add_library(multigrain::analytic ALIAS multigrain_analytic)
target_include_directories(multigrain_analytic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_analytic
  PUBLIC multigrain::common Eigen3::Eigen GSL::gsl
  PRIVATE $<BUILD_INTERFACE:multigrain_flags> fmt::fmt)
