// Particle placement: uniform lines, cubic and hexagonal close-packed lattices, and 1D density
// profiles by stretching a uniform distribution (mass coordinate matching, Herant 1994 / Price
// 2012 "stretch mapping").
#pragma once

#include <array>
#include <functional>
#include <vector>

namespace multigrain::solver {

enum class LatticeKind { kCubic, kClosePacked };

struct LatticePoints {
  std::array<std::vector<double>, 3> x;
  std::array<double, 3> lo{}, hi{};  // the periodic cell the lattice tiles exactly
  double spacing = 0.0;               // nearest-neighbour distance
};

/// n points per axis (cubic), or the close-packed (fcc) arrangement: n points along each row,
/// rows offset by half a spacing, layers stacked ABC; it tiles a periodic box starting at lo.
LatticePoints make_lattice(int dim, LatticeKind kind, std::array<int, 3> n, double spacing,
                           std::array<double, 3> lo);

/// Maps coordinates uniformly distributed on [a, b] so that they follow the density rho(x):
/// M(x_new) = M(b) (x_old - a)/(b - a), with M the cumulative mass from a (cumulative(x) must be
/// increasing, cumulative(a) = 0). Newton's method, to round-off.
void stretch_map(std::vector<double>& x, double a, double b,
                 const std::function<double(double)>& cumulative,
                 const std::function<double(double)>& density);

/// Equal-mass particles for a horizontally uniform, vertically stratified density rho(z),
/// symmetric about z = 0, in a periodic square box of side Lxy with z in [-zmax, zmax]: layers of
/// square lattices whose in-plane count follows the local spacing (m/rho)^(1/3), so that the
/// particle spacing is nearly isotropic at every height (a single lattice stretched in z becomes
/// a stack of flat sheets where rho is low, and SPH then overestimates rho there). Layers sit at
/// the mass midpoints of their slabs; alternate layers are offset by half a spacing.
/// `half_mass(z)` is the mass per unit area between 0 and z, `density(z)` its derivative.
struct StratifiedColumn {
  LatticePoints points;  // x[0], x[1] in [0, Lxy), x[2] = z
  double mass = 0.0;     // per particle
};
StratifiedColumn make_stratified_column(double Lxy, int n_midplane, double zmax,
                                        const std::function<double(double)>& half_mass,
                                        const std::function<double(double)>& density);

/// The column as Phantom's dustsettle set-up builds it (setup_dustsettle.f90 at f68ddd7, with
/// set_unifdis 'closepacked' stretched along the vertical): one close-packed lattice of spacing
/// dx = Lx/n, n along x, 24 layers deep in y (Ly = 24 sqrt(6)/3 dx, Phantom's 2 dz), and rows
/// in z (an even count, the nearest to 2 zmax/(sqrt(3)/2 dx)) spread uniformly over [-zmax,
/// zmax], then stretched in z so that equal masses follow `cumulative(z)`, the mass per unit
/// area from -zmax. The in-plane count is the same at every height: the spacing is anisotropic
/// (flat sheets where rho is low), which is Phantom's column, kept to compare like for like.
/// The particles of that column, n x rows x 24, without building it (to recognise a dump's).
std::size_t phantom_column_size(double Lx, int n, double zmax);
StratifiedColumn make_phantom_column(double Lx, int n, double zmax,
                                     const std::function<double(double)>& cumulative,
                                     const std::function<double(double)>& density);

}  // namespace multigrain::solver
