// Fuzz target: Phantom's native dump reader on arbitrary bytes. Any input either reads or
// throws an exception with a message; a crash, a sanitizer report, a hang or a snapshot whose
// arrays disagree in length is a finding.
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include "multigrain/readers/readers.hpp"
#include "snapshot_invariants.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto file = multigrain::readers::read_phantom_native_bytes(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz-input");
    multigrain::fuzz::abort_unless_consistent(file.snapshot, 3);
  } catch (const std::exception&) {
    // A clear error is the right answer to a bad file.
  }
  return 0;
}
