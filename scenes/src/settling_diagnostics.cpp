// Settling-column diagnostics (settling_diagnostics.hpp).
#include "multigrain/scenes/settling_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "multigrain/solver/kernels.hpp"

namespace multigrain::scenes {

using solver::Snapshot;

std::pair<double, bool> LateralProfile::front(std::size_t j, double half) const {
  const auto& e = eps[j];
  if (z.empty()) return {0.0, false};
  if (e.back() < half) return {0.0, true};
  for (std::size_t k = z.size() - 1; k-- > 0;)
    if (e[k] < half)
      return {z[k + 1] + (half - e[k + 1]) * (z[k] - z[k + 1]) / (e[k] - e[k + 1]), true};
  return {z[0], false};
}

double LateralProfile::at(std::size_t j, double zi) const {
  if (z.empty()) return 0.0;
  const double k = std::clamp((z.front() - zi) / dz, 0.0, double(z.size() - 1));
  const auto k0 = std::size_t(k);
  const std::size_t k1 = std::min(k0 + 1, z.size() - 1);
  const double w = k - double(k0);
  return (1 - w) * eps[j][k0] + w * eps[j][k1];
}

LateralProfile lateral_dust_profile(const Snapshot& snap, int zaxis, double width) {
  const std::size_t n = snap.size(), ns = snap.eps.size();
  const auto& zs = snap.x[std::size_t(zaxis)];
  LateralProfile p;
  double top = 0.0, h_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    top = std::max(top, std::abs(zs[i]));
    h_min = std::min(h_min, width * snap.h[i]);
  }
  p.dz = 0.1 * h_min;
  const auto cells = std::size_t(top / p.dz) + 1;
  p.eps.assign(ns, std::vector<double>(cells, 0.0));
  std::vector<double> weight(cells, 0.0);
  for (std::size_t k = 0; k < cells; ++k) p.z.push_back(top - double(k) * p.dz);
  for (std::size_t i = 0; i < n; ++i) {
    const double zi = std::abs(zs[i]), hi = width * snap.h[i];
    // Grid points within 2 h of the particle: top - k dz in [zi - 2h, zi + 2h]. The kernel's
    // normalisation cancels in the ratio.
    const double k_lo = std::max(0.0, std::ceil((top - zi - 2 * hi) / p.dz));
    const double k_hi = std::min(double(cells - 1), std::floor((top - zi + 2 * hi) / p.dz));
    for (auto k = std::size_t(k_lo); double(k) <= k_hi; ++k) {
      const double q = std::abs(p.z[k] - zi) / hi;
      const double w = solver::CubicSpline::f(q) * snap.m[i] / hi;
      weight[k] += w;
      for (std::size_t j = 0; j < ns; ++j) p.eps[j][k] += w * snap.eps[j][i];
    }
  }
  for (std::size_t j = 0; j < ns; ++j)
    for (std::size_t k = 0; k < cells; ++k)
      p.eps[j][k] = weight[k] > 0 ? p.eps[j][k] / weight[k] : 0.0;
  return p;
}

double spacing_at(const Snapshot& snap, int zaxis, double z, double layer_area) {
  const std::size_t np = snap.size();
  const auto& zs = snap.x[std::size_t(zaxis)];
  const auto spacing = [&](std::size_t i) {
    return std::pow(snap.m[i] / snap.rho[i], 1.0 / double(snap.dim));
  };
  std::vector<std::size_t> order(np);
  std::iota(order.begin(), order.end(), std::size_t(0));
  const auto nearer = [&](std::size_t a, std::size_t b) {
    return std::abs(std::abs(zs[a]) - z) < std::abs(std::abs(zs[b]) - z);
  };
  std::size_t count = 2;
  if (snap.dim == 3) {
    const std::size_t nearest = *std::min_element(order.begin(), order.end(), nearer);
    const double s = spacing(nearest);
    count = std::max<std::size_t>(2, std::size_t(std::lround(2.0 * layer_area / (s * s))));
  }
  count = std::min(count, np);
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(count), order.end(), nearer);
  double sum = 0.0;
  for (std::size_t k = 0; k < count; ++k) sum += spacing(order[k]);
  return sum / double(count);
}

double dust_share_above(const Snapshot& snap, int zaxis, std::size_t j, double height) {
  double above = 0.0, all = 0.0;
  for (std::size_t i = 0; i < snap.size(); ++i) {
    const double md = snap.m[i] * snap.eps[j][i];
    all += md;
    if (std::abs(snap.x[std::size_t(zaxis)][i]) > height) above += md;
  }
  return all > 0 ? above / all : 0.0;
}

ColumnFront column_front_1d(const Snapshot& snap, int zaxis, std::size_t j, double half,
                            double above_dust, double above_full) {
  const auto& zs = snap.x[std::size_t(zaxis)];
  double sum = 0.0;
  bool all_resolved = true;
  for (const double side : {1.0, -1.0}) {
    std::vector<std::pair<double, double>> column;  // (height on this side, eps_j), top first
    for (std::size_t i = 0; i < snap.size(); ++i)
      if (side * zs[i] >= 0) column.push_back({side * zs[i], snap.eps[j][i]});
    std::sort(column.begin(), column.end(), std::greater<>());
    std::size_t top = 0;
    while (top < column.size() && column[top].first > above_dust) ++top;
    std::size_t full = top;
    while (full < column.size() && column[full].first > above_full) ++full;
    std::size_t k = top;
    while (k < column.size() && column[k].second < half) ++k;
    all_resolved = all_resolved && k > full && k < column.size();
    if (k == top || k == column.size()) {
      sum += column.empty() ? 0.0 : column[std::min(k, column.size() - 1)].first;
      continue;
    }
    const auto [z_in, eps_in] = column[k];        // still dusty
    const auto [z_out, eps_out] = column[k - 1];  // depleted, above it
    sum += z_in + (half - eps_in) * (z_out - z_in) / (eps_out - eps_in);
  }
  return {0.5 * sum, all_resolved};
}

ColumnFront column_front_3d(const LateralProfile& profile, const Snapshot& snap, int zaxis,
                            std::size_t j, double half, double above_full) {
  const auto [height, found] = profile.front(j, half);
  bool emptied = false;
  for (std::size_t i = 0; i < snap.size() && !emptied; ++i)
    emptied = std::abs(snap.x[std::size_t(zaxis)][i]) <= above_full && snap.eps[j][i] < half;
  return {height, found && emptied};
}

double tva_valid_below(const std::function<double(double)>& stokes, double top, double unlimited) {
  if (stokes(0.0) >= 1.0) return 0.0;
  if (stokes(top) < 1.0) return unlimited;
  double lo = 0.0, hi = top;
  for (int it = 0; it < 60; ++it) (stokes(0.5 * (lo + hi)) < 1.0 ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

}  // namespace multigrain::scenes
