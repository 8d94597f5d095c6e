// The calibration loop: our own plain scalar SPH density sum over a prebuilt neighbour list (3D
// periodic cubic lattice, cubic spline, hfact 1.2, 57 neighbours within 2h), kept in this
// header so that every benchmark of this process can quote its cost as a ratio to it
// (`x_calibration`). Its ns/pair measures the machine (and whatever else runs on it), not our
// code: it is deliberately not tuned, so it must stay a one-particle-at-a-time loop with a
// branchy kernel, minimum-image separations and an index gather, and must not change when the
// solver does. The ratio holds within one period of one machine (an A/B), not between machines:
// benchmarks/compare.py gives no verdict on it against a committed baseline.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace multigrain::bench {

class CalibrationLoop {
 public:
  /// per_side^3 particles on a unit periodic cubic lattice, with their neighbour lists.
  explicit CalibrationLoop(int per_side = 47) : n_(per_side), dx_(1.0 / per_side), h_(1.2 * dx_) {
    const std::size_t count = std::size_t(n_) * n_ * n_;
    x_.resize(count);
    y_.resize(count);
    z_.resize(count);
    rho_.resize(count);
    m_.assign(count, dx_ * dx_ * dx_);
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j)
        for (int k = 0; k < n_; ++k) {
          const std::size_t a = index(i, j, k);
          x_[a] = i * dx_;
          y_[a] = j * dx_;
          z_[a] = k * dx_;
        }
    const double support = 2.0 * h_;
    const int reach = int(support / dx_) + 1;
    offsets_.assign(count + 1, 0);
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j)
        for (int k = 0; k < n_; ++k) {
          for (int di = -reach; di <= reach; ++di)
            for (int dj = -reach; dj <= reach; ++dj)
              for (int dk = -reach; dk <= reach; ++dk)
                if ((di * di + dj * dj + dk * dk) * dx_ * dx_ < support * support)
                  neighbours_.push_back(int(index(wrap(i + di), wrap(j + dj), wrap(k + dk))));
          offsets_[index(i, j, k) + 1] = neighbours_.size();
        }
  }

  [[nodiscard]] std::size_t pairs() const { return neighbours_.size(); }
  [[nodiscard]] double density_of(std::size_t a) const { return rho_[a]; }

  /// One density sum over every particle (the timed work).
  void sum() {
    const double inv_h = 1.0 / h_, box = 1.0;
    const double norm = inv_h * inv_h * inv_h / std::numbers::pi;
    const std::size_t count = rho_.size();
    for (std::size_t a = 0; a < count; ++a) {
      double total = 0.0;
      for (std::size_t e = offsets_[a]; e < offsets_[a + 1]; ++e) {
        const int b = neighbours_[e];
        double sx = x_[a] - x_[b], sy = y_[a] - y_[b], sz = z_[a] - z_[b];
        sx -= box * std::round(sx / box);
        sy -= box * std::round(sy / box);
        sz -= box * std::round(sz / box);
        const double q = std::sqrt(sx * sx + sy * sy + sz * sz) * inv_h;
        double w = 0.0;
        if (q < 1.0) {
          w = 1.0 - 1.5 * q * q + 0.75 * q * q * q;
        } else if (q < 2.0) {
          const double t = 2.0 - q;
          w = 0.25 * t * t * t;
        }
        total += m_[b] * w;
      }
      rho_[a] = total * norm;
    }
  }

  /// ns per pair of one sum: the median of `repeats` timed sums (as pairloop.cpp: 7), or with
  /// `fastest` the fastest of them.
  double ns_per_pair(int repeats = 7, bool fastest = false) {
    std::vector<double> seconds;
    for (int r = 0; r < repeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      sum();
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(seconds.begin(), seconds.end());
    return seconds[fastest ? 0 : seconds.size() / 2] * 1e9 / double(pairs());
  }

 private:
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return (std::size_t(i) * n_ + j) * n_ + k;
  }
  [[nodiscard]] int wrap(int i) const { return (i + n_) % n_; }

  int n_;
  double dx_, h_;
  std::vector<double> x_, y_, z_, rho_, m_;
  std::vector<std::size_t> offsets_;
  std::vector<int> neighbours_;
};

/// The calibration of this process: measured once, at first use (about a second), as the
/// fastest of 15 sums. Another job on the machine only ever slows a sum, so the fastest is the
/// least disturbed; the median of 7 that this used before put one A/B run's force pass at
/// 0.43x against 0.66x from the same run's own calibration benchmark.
inline double calibration_ns_per_pair() {
  static const double ns = [] {
    CalibrationLoop loop;
    return loop.ns_per_pair(15, true);
  }();
  return ns;
}

}  // namespace multigrain::bench
