// The SPH density bias of a uniform particle lattice by brute force, with the kernels written
// out here on their own: the independent truth against which the density offset that the wave
// scenes remove (compare_unbiased) is checked.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "multigrain/scenes/scenes.hpp"

namespace multigrain::scenes {
namespace {

constexpr double kPi = std::numbers::pi;

/// The M4 cubic spline in its polynomial form (Monaghan 1992, ARA&A 30, 543, eq. 2.6), with
/// sigma = 2/3, 10/(7 pi), 1/pi in 1, 2, 3 dimensions.
double cubic(double q, int dim) {
  const double sigma[] = {2.0 / 3.0, 10.0 / (7.0 * kPi), 1.0 / kPi};
  double f = 0.0;
  if (q < 1.0)
    f = 1.0 - 1.5 * q * q + 0.75 * q * q * q;
  else if (q < 2.0)
    f = 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q);
  return sigma[dim - 1] * f;
}

/// The M6 quintic spline (Morris 1996; Price 2012, JCP 231, 759, eq. 8), piece by piece, with
/// sigma = 1/120, 7/(478 pi), 1/(120 pi).
double quintic(double q, int dim) {
  const double sigma[] = {1.0 / 120.0, 7.0 / (478.0 * kPi), 1.0 / (120.0 * kPi)};
  const auto p5 = [](double x) { return x * x * x * x * x; };
  double f = 0.0;
  if (q < 1.0)
    f = p5(3.0 - q) - 6.0 * p5(2.0 - q) + 15.0 * p5(1.0 - q);
  else if (q < 2.0)
    f = p5(3.0 - q) - 6.0 * p5(2.0 - q);
  else if (q < 3.0)
    f = p5(3.0 - q);
  return sigma[dim - 1] * f;
}

}  // namespace

double lattice_density_bias(solver::KernelKind kernel, int dim, double hfact,
                            const std::array<std::vector<double>, 3>& x,
                            const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  double (*w)(double, int) = nullptr;
  double radius = 0.0;
  if (kernel == solver::KernelKind::kCubic) {
    w = cubic;
    radius = 2.0;
  } else if (kernel == solver::KernelKind::kQuintic) {
    w = quintic;
    radius = 3.0;
  } else {
    return NAN;
  }
  const std::size_t n = x[0].size();
  if (n == 0 || dim < 1 || dim > 3) return NAN;
  if (!(hfact > 0)) hfact = solver::default_hfact(kernel);
  double volume = 1.0;
  std::array<double, 3> box{};
  for (int d = 0; d < dim; ++d) {
    box[d] = hi[d] - lo[d];
    volume *= box[d];
  }
  const double nominal = double(n) / volume;  // unit particle masses
  const double h_guess = hfact * std::pow(1.0 / nominal, 1.0 / dim);
  // Every separation within 1.5 times the guessed support, over as many images as it spans.
  const double cut = 1.5 * radius * h_guess;
  std::array<int, 3> images{0, 0, 0};
  for (int d = 0; d < dim; ++d) images[d] = int(std::ceil(cut / box[d]));
  const std::size_t samples = std::min<std::size_t>(n, 16);
  double sum = 0.0;
  for (std::size_t k = 0; k < samples; ++k) {
    const std::size_t a = k * n / samples;
    std::vector<double> r;
    for (std::size_t b = 0; b < n; ++b)
      for (int i = -images[0]; i <= images[0]; ++i)
        for (int j = -images[1]; j <= images[1]; ++j)
          for (int l = -images[2]; l <= images[2]; ++l) {
            const int shift[3] = {i, j, l};
            double r2 = 0.0;
            for (int d = 0; d < dim; ++d) {
              const double dx = x[d][a] - x[d][b] + shift[d] * box[d];
              r2 += dx * dx;
            }
            if (r2 < cut * cut) r.push_back(std::sqrt(r2));
          }
    double h = h_guess, rho = nominal;
    for (int iteration = 0; iteration < 200; ++iteration) {
      rho = 0.0;
      for (double rab : r) rho += w(rab / h, dim);
      rho /= std::pow(h, dim);
      const double h_new = hfact * std::pow(1.0 / rho, 1.0 / dim);
      const bool converged = std::abs(h_new - h) <= 1e-14 * h;
      h = h_new;
      if (converged) break;
    }
    if (radius * h > cut) return NAN;  // the support outgrew the separations gathered
    sum += rho;
  }
  return sum / double(samples) / nominal - 1.0;
}

}  // namespace multigrain::scenes
