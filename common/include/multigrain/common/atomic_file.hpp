// Writing output files so that an interrupted run never leaves a corrupt file in place of a good
// one: write to a temporary sibling, then rename over the target (rename is atomic on POSIX).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace multigrain {

/// Calls write(tmp_path) and renames tmp_path to `path` only if write returns without throwing.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path&)>& write);
/// Atomically replaces `path` with `content`.
void write_text_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace multigrain
