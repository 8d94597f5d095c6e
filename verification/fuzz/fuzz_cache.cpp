// Fuzz target: the `verify --cache` entry reader on arbitrary bytes. It never throws; a summary
// it accepts is an object; a crash, a sanitizer report or a hang is a finding.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "multigrain/studies/cache_entry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool need_profiles : {false, true}) {
    const auto summary = multigrain::studies::cached_summary(text, "fuzz-build", need_profiles);
    if (!summary.is_null() && !summary.is_object()) std::abort();
  }
  return 0;
}
