// A `verify --cache` entry: one finished run's summary, kept for reuse by the same build. An
// entry is reused only when it is whole and unchanged since it was written (a checksum of its
// summary); anything else is redone, never judged.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace multigrain::studies {

/// FNV-1a, 64 bit: a cache key and checksum, not a security measure.
std::uint64_t fnv1a(const std::string& data, std::uint64_t hash = 14695981039346656037ull);

/// The entry written for a finished run of `scene` with `params` by the build `identity`.
nlohmann::json cache_entry(const std::string& identity, const std::string& scene,
                           const std::map<std::string, std::string>& params,
                           const nlohmann::json& summary);

/// The summary of the entry `text` when it was written by the build `identity`, holds a summary
/// whose checksum matches, and (need_profiles) has the profiles a report needs; else null.
/// Never throws on any text.
nlohmann::json cached_summary(const std::string& text, const std::string& identity,
                              bool need_profiles);

}  // namespace multigrain::studies
