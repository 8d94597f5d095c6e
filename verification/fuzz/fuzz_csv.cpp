// Fuzz target: the CSV snapshot layout on arbitrary text. Any input either reads or throws an
// exception with a message; a crash, a sanitizer report or inconsistent array lengths is a
// finding.
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include "multigrain/readers/readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto file = multigrain::readers::read_csv_text(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz-input.csv");
    const auto& s = file.snapshot;
    for (int d = 0; d < s.dim; ++d)
      if (s.x[std::size_t(d)].size() != s.size()) std::abort();
    for (const auto& eps : s.eps)
      if (eps.size() != s.size()) std::abort();
  } catch (const std::exception&) {
  }
  return 0;
}
