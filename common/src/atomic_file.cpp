// Atomic file replacement (see atomic_file.hpp).
#include "multigrain/common/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace multigrain {
namespace {

namespace fs = std::filesystem;

/// The temporary being written, for remove_pending_temporary (a signal handler may read it at
/// any moment: a fixed buffer, published by the flag).
char pending_path[PATH_MAX];
std::atomic<bool> pending{false};

constexpr const char* kSuffix = ".tmp.";

/// The name part of the temporary, before its PID.
std::string temporary_stem(const fs::path& path) {
  // NAME_MAX counts bytes; 20 digits hold any PID.
  constexpr std::size_t kRoom = NAME_MAX - 5 - 20;
  std::string name = path.filename().string();
  if (name.size() > kRoom) name.resize(kRoom);
  return name + kSuffix;
}

bool is_device_or_pipe(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  return !ec && fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status);
}

/// Removes NAME.tmp.PID siblings whose process no longer exists: a kill inside a write (or a
/// second signal) leaves one; a live process's temporary is never touched.
void remove_stale_temporaries(const fs::path& path) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string stem = temporary_stem(path);
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= stem.size() || name.compare(0, stem.size(), stem) != 0) continue;
    const std::string digits = name.substr(stem.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const long pid = std::strtol(digits.c_str(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid_t(pid), 0) == -1 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

}  // namespace

fs::path temporary_sibling(const fs::path& path) {
  return path.parent_path() / (temporary_stem(path) + std::to_string(::getpid()));
}

void probe_writable(const fs::path& path) {
  if (is_device_or_pipe(path)) return;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  const std::size_t name_bytes = path.filename().string().size();
  if (name_max > 0 && name_bytes > std::size_t(name_max))
    throw std::runtime_error("its name is " + std::to_string(name_bytes) +
                             " bytes long; the file system takes at most " +
                             std::to_string(name_max));
  const fs::path tmp = temporary_sibling(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    const int error = errno;
    if (error == EEXIST) return;  // our own temporary from a write in progress
    throw std::runtime_error("cannot create " + tmp.string() + ": " + std::strerror(error));
  }
  ::close(fd);
  ::unlink(tmp.c_str());
}

void remove_pending_temporary() noexcept {
  if (pending.load()) ::unlink(pending_path);
}

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  // A device or a pipe (/dev/null, /dev/stdout, a FIFO) is written in place: renaming a
  // temporary over it would replace the device itself (as root, /dev/null became a file).
  if (is_device_or_pipe(path)) {
    write(path);
    return;
  }
  remove_stale_temporaries(path);
  const fs::path tmp = temporary_sibling(path);
  const std::string tmp_text = tmp.string();
  if (tmp_text.size() >= sizeof pending_path)
    throw std::runtime_error("path too long (" + std::to_string(tmp_text.size()) +
                             " bytes, at most " + std::to_string(PATH_MAX - 1) + "): " + tmp_text);
  std::memcpy(pending_path, tmp_text.c_str(), tmp_text.size() + 1);
  pending.store(true);
  try {
    write(tmp);
    // A test hook (verification/restart_test.sh): hold the finished temporary this many
    // seconds before the rename, so that a kill lands inside the write for certain.
    if (const char* hold = std::getenv("MULTIGRAIN_TEST_HOLD_WRITE"))
      std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(hold)));
    fs::rename(tmp, path);
    pending.store(false);
  } catch (...) {
    pending.store(false);
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void write_text_atomically(const fs::path& path, const std::string& content) {
  write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open " + tmp.string() + " for writing");
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("failed writing " + tmp.string());
  });
}

}  // namespace multigrain
