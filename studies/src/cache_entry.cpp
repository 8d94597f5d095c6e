// A `verify --cache` entry (see cache_entry.hpp).
#include "multigrain/studies/cache_entry.hpp"

#include <fmt/format.h>

namespace multigrain::studies {
namespace {

using nlohmann::json;

std::string summary_checksum(const json& summary) {
  return fmt::format("{:016x}", fnv1a(summary.dump()));
}

/// The string member `key` of `object`, or "" when it is missing or not a string.
std::string text_member(const json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

std::uint64_t fnv1a(const std::string& data, std::uint64_t hash) {
  for (unsigned char c : data) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

json cache_entry(const std::string& identity, const std::string& scene,
                 const std::map<std::string, std::string>& params, const json& summary) {
  return json{{"identity", identity},
              {"scene", scene},
              {"params", params},
              {"summary", summary},
              {"summary_checksum", summary_checksum(summary)}};
}

json cached_summary(const std::string& text, const std::string& identity, bool need_profiles) {
  const json stored = json::parse(text, nullptr, false);
  if (!stored.is_object() || text_member(stored, "identity") != identity) return nullptr;
  const auto summary = stored.find("summary");
  if (summary == stored.end() || !summary->is_object() ||
      text_member(stored, "summary_checksum") != summary_checksum(*summary))
    return nullptr;
  if (summary->contains("failed") && !(*summary)["failed"].is_string()) return nullptr;
  if (need_profiles && !summary->contains("profiles") && !summary->contains("failed"))
    return nullptr;
  return *summary;
}

}  // namespace multigrain::studies
