# Snapshot readers for `multigrain check`: Phantom's native dumps and phantom2hdf5 files, and
# multigrain's own HDF5 snapshots; and what a Phantom dump means as our scene parameters.
add_library(multigrain_readers src/phantom.cpp src/readers.cpp src/hdf5_support.cpp
  src/phantom_mapping.cpp src/multigrain_snapshot_writer.cpp)
add_library(multigrain::readers ALIAS multigrain_readers)
target_include_directories(multigrain_readers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(multigrain_readers
  PUBLIC multigrain::solver multigrain::common
  PRIVATE $<BUILD_INTERFACE:multigrain_flags> fmt::fmt HDF5::HDF5)
