add_library(multigrain_common src/params.cpp src/table.cpp src/atomic_file.cpp)
add_library(multigrain::common ALIAS multigrain_common)
target_include_directories(multigrain_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(multigrain_common PUBLIC fmt::fmt PRIVATE multigrain_flags)
