# testing: GoogleTest helpers for a user's own tests (header-only; the user links GoogleTest).
add_library(multigrain_testing INTERFACE)
add_library(multigrain::testing ALIAS multigrain_testing)
target_include_directories(multigrain_testing INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_testing INTERFACE multigrain::check multigrain::studies)
