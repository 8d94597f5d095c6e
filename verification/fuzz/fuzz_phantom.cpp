// Fuzz target: Phantom's native dump reader on arbitrary bytes. Any input either reads or
// throws an exception with a message; a crash, a sanitizer report, a hang or a snapshot whose
// arrays disagree in length is a finding.
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include "multigrain/readers/readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto file = multigrain::readers::read_phantom_native_bytes(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz-input");
    const auto& s = file.snapshot;
    for (int d = 0; d < 3; ++d)
      if (s.x[std::size_t(d)].size() != s.size() || s.v[std::size_t(d)].size() != s.size())
        std::abort();
    if (s.h.size() != s.size() || s.rho.size() != s.size()) std::abort();
    for (const auto& eps : s.eps)
      if (eps.size() != s.size()) std::abort();
    for (const auto& phase : s.dust_phases)
      if (phase.h.size() != phase.size() || phase.x[0].size() != phase.size()) std::abort();
  } catch (const std::exception&) {
    // A clear error is the right answer to a bad file.
  }
  return 0;
}
