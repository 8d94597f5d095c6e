// Writing output files so that an interrupted run never leaves a corrupt file in place of a good
// one: write to a temporary sibling, then rename over the target (rename is atomic on POSIX).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace multigrain {

/// Calls write(tmp_path) and renames tmp_path to `path` only if write returns without throwing.
/// Temporaries left by processes that no longer exist (killed in a write) are removed first.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path&)>& write);
/// Atomically replaces `path` with `content`.
void write_text_atomically(const std::filesystem::path& path, const std::string& content);

/// The temporary sibling write_atomically uses for `path` in this process: NAME.tmp.PID, the
/// name shortened so that it fits the file system's name limit when NAME is near it.
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

/// Throws std::runtime_error with the system's reason when `path` could not be written by
/// write_atomically: its temporary sibling is created and removed again. A device or pipe is
/// left alone (written in place).
void probe_writable(const std::filesystem::path& path);

/// Removes the temporary of the write in progress, if any. Async-signal-safe: for a signal
/// handler that ends the program inside a write.
void remove_pending_temporary() noexcept;

}  // namespace multigrain
