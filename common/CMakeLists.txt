# The build's own record (common/cmake/build_info.cmake), regenerated at every build.
set(MULTIGRAIN_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(build_flags "${CMAKE_BUILD_TYPE}; ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}; \
${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}; native=${MULTIGRAIN_NATIVE} \
sanitize=${MULTIGRAIN_SANITIZE} fault=${MULTIGRAIN_FAULT}")
add_custom_target(multigrain_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${MULTIGRAIN_BUILD_INFO}
    -DVERSION=${PROJECT_VERSION} "-DFLAGS=${build_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${MULTIGRAIN_BUILD_INFO}
  COMMENT "Recording the commit and flags of this build"
  VERBATIM)

add_library(multigrain_common src/params.cpp src/table.cpp src/atomic_file.cpp src/mutants.cpp
  src/memory_budget.cpp
  ${MULTIGRAIN_BUILD_INFO})
add_library(multigrain::common ALIAS multigrain_common)
add_dependencies(multigrain_common multigrain_build_info)
target_include_directories(multigrain_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_common PUBLIC fmt::fmt PRIVATE $<BUILD_INTERFACE:multigrain_flags>)
