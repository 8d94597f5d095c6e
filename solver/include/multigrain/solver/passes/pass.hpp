// What every pass shares: a timer per pass name, the declaration of what a pass reads and
// writes, and the convention for time-step bounds (a pass returns the largest step its physics
// allows, or kNoBound).
#pragma once

#include <chrono>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace multigrain::solver {

/// Below this many particles the passes run on one thread: the fork/join cost would dominate.
inline constexpr std::size_t kSerialBelow = 4096;

inline constexpr double kNoBound = std::numeric_limits<double>::infinity();

/// Accumulates wall time per pass name.
class PassTimer {
 public:
  class Scope {
   public:
    Scope(PassTimer& t, const char* name)
        : timer_(t), name_(name), start_(std::chrono::steady_clock::now()) {}
    ~Scope() {
      timer_.seconds[name_] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PassTimer& timer_;
    const char* name_;
    std::chrono::steady_clock::time_point start_;
  };
  std::map<std::string, double> seconds;
};

/// A pass's data contract: the quantities it reads and the ones it writes, by name (particle
/// arrays as in ParticleSet, registered fields by their names, other passes' outputs as
/// "<pass>.<output>"). The solver checks at construction that every read is persistent state
/// or written by an earlier pass of the order it runs.
struct PassInfo {
  std::string_view name;
  std::vector<std::string_view> reads;
  std::vector<std::string_view> writes;
};

}  // namespace multigrain::solver
