# capi: the C interface over the analytic library and the error norms (multigrain/multigrain.h),
# for C and Fortran codes (examples/fortran/).
add_library(multigrain_capi src/capi.cpp)
add_library(multigrain::capi ALIAS multigrain_capi)
target_include_directories(multigrain_capi PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_capi
  PUBLIC multigrain::analytic multigrain::scenes PRIVATE $<BUILD_INTERFACE:multigrain_flags>)
