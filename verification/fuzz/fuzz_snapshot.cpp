// Fuzz target: the HDF5 snapshot readers (ours, the checkpoint `run --restart` reads, and
// Phantom's conversion) through read_snapshot, the entry point of `check`, on arbitrary bytes
// written to a file (libhdf5 reads files). Any input either reads or throws an exception with a
// message; a crash, a sanitizer report, a hang or a snapshot whose arrays disagree in length is
// a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "multigrain/readers/readers.hpp"
#include "snapshot_invariants.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("multigrain-fuzz-snapshot-" + std::to_string(::getpid()) + ".h5");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    const auto file = multigrain::readers::read_snapshot(path, "auto");
    multigrain::fuzz::abort_unless_consistent(file.snapshot, file.snapshot.dim);
  } catch (const std::exception&) {
    // A clear error is the right answer to a bad file.
  }
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  return 0;
}
