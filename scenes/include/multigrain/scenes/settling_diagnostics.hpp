// What a settling column's snapshot says about its dust, independent of how it was set up: the
// laterally averaged dust profile of a 3D column, each species' settling front (1D: between the
// particles that bracket it; 3D: on the averaged profile), the share of a species' dust above a
// height, the local particle spacing, and the height below which a species' terminal-velocity
// approximation holds. The settling scene reads its snapshots with these; so can a user's own.
#pragma once

#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

#include "multigrain/solver/snapshot.hpp"

namespace multigrain::scenes {

/// The dust fractions of a column averaged over each height |z|: eps_j(z) = sum_b m_b eps_j,b
/// w(|z| - |z_b|, h_b) / sum_b m_b w(|z| - |z_b|, h_b), w the 1D cubic spline (support 2 h_b),
/// on a grid of heights from the top particle down to the midplane, the two sides folded
/// together (the column is symmetric): a mass-weighted average over each height, smoothed over
/// the particles' own resolution.
struct LateralProfile {
  double dz = 0.0;
  std::vector<double> z;                 // grid heights, top first
  std::vector<std::vector<double>> eps;  // per species, on the grid
  /// Where eps_j, going up from the midplane, first falls below `half` (linear between grid
  /// points), and whether it does below the top (false: dusty up to the top). From below,
  /// because a few dusty particles stranded above the front would stop a search from the top
  /// early.
  [[nodiscard]] std::pair<double, bool> front(std::size_t j, double half) const;
  /// eps_j at height |z| = zi, linear between grid points (the top value above the grid).
  [[nodiscard]] double at(std::size_t j, double zi) const;
};

/// The profile of `snap` along axis `zaxis`; `width` scales each particle's smoothing length:
/// 1 for the profile fronts are read on, 1/4 (support h/2, less than a layer spacing) for an
/// average over one height only. The grid spacing is a tenth of the smallest smoothing length.
LateralProfile lateral_dust_profile(const solver::Snapshot& snap, int zaxis, double width = 1.0);

/// The mean particle spacing (m/rho)^(1/dim) of the particles nearest the height |z| = z: in 1D
/// the nearest two (one a side of the midplane), in 3D the nearest two layers' worth (two times
/// layer_area over the nearest particle's spacing squared), so that the irregular layers of a
/// relaxed column average out.
double spacing_at(const solver::Snapshot& snap, int zaxis, double z, double layer_area);

/// The share of species j's dust mass at |z| above `height` (0 for a species with no dust).
double dust_share_above(const solver::Snapshot& snap, int zaxis, std::size_t j, double height);

/// A species' settling front: its height, and whether it is resolved (has left the top).
struct ColumnFront {
  double height = 0.0;
  bool resolved = false;
};

/// The front of species j in a 1D column, where eps_j coming down from the depleted top first
/// reaches `half`: linear between the two particles that bracket it, on each side of the
/// midplane, the two averaged. Particles above `above_dust` started without dust (a gas tail);
/// the front is resolved once the top particle that started with all of its dust (below
/// `above_full`) has fallen below half, on both sides. Unresolved, the height is that of the
/// first particle at or above half (or the lowest).
ColumnFront column_front_1d(const solver::Snapshot& snap, int zaxis, std::size_t j, double half,
                            double above_dust, double above_full);

/// The front of species j in a 3D column, read on its lateral profile; resolved once the profile
/// crosses `half` below its top and some particle that started with all of its dust (below
/// `above_full`) has lost half of it (the empty gas above the dust puts the profile's crossing
/// near the dust top from the start).
ColumnFront column_front_3d(const LateralProfile& profile, const solver::Snapshot& snap, int zaxis,
                            std::size_t j, double half, double above_full);

/// The height below which a terminal-velocity approximation holds: where the Stokes number
/// stokes(z), increasing with height, reaches 1, by bisection on [0, top]; 0 if it is already 1
/// at the midplane, `unlimited` if it stays below 1 up to `top`.
double tva_valid_below(const std::function<double(double)>& stokes, double top, double unlimited);

}  // namespace multigrain::scenes
