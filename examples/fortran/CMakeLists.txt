# A Fortran program calling multigrain's C interface through iso_c_binding (as Phantom, or any
# Fortran SPH code, would from its own tests).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/multigrain/is/installed
#   cmake --build build && ./build/check_dustywave
cmake_minimum_required(VERSION 3.25)
project(multigrain_fortran LANGUAGES C CXX Fortran)
find_package(multigrain 0.1 CONFIG REQUIRED)
add_executable(check_dustywave check_dustywave.f90)
target_link_libraries(check_dustywave PRIVATE multigrain::capi)
# The libraries are C++: link with the C++ driver so that its runtime comes along.
set_target_properties(check_dustywave PROPERTIES LINKER_LANGUAGE CXX)
