// A tabulated, exactly sampled piecewise-constant 2D density over a filter's square support
// [-r, r]², proportional (up to the tabulation) to |f|: what importance-samples a pixel filter that
// has no closed-form inverse CDF (pbrt-v4's FilterSampler idea). Differences from pbrt's table:
//
// - Bins hold equal probability rather than equal width: the marginal in y is cut into ny bins of
//   mass 1/ny each, and each of those rows' conditionals in x into nx bins of mass 1/nx, every bin
//   carrying the mean of |f| over it. Sampling is then a multiply, a floor and a lerp per axis, no
//   search (the cost of a box filter), and the table is fine where the filter is large.
// - The weight is the filter's exact value over the density, f(p) / pdf(p), not the tabulated
//   value, so the estimate is unbiased for the filter itself, not for its staircase.
//
// u ↦ p is monotone in u.y, and in u.x within each row (marginal, then conditional), so the
// stratification of the camera's joint Sobol' net (renderer/sampler.h) carries over to the offsets.
// Separable filters (f(x, y) = g(x)·g(y), all of Sweep's) keep one conditional row for all rows.
#pragma once
#include <functional>
#include <vector>

#include "renderer/math.h"

namespace sweep {

class FilterTable {
 public:
  FilterTable() = default;
  // f(x, y) = g(x)·g(y) on [-r, r]², tabulated with n equal-mass bins per axis.
  static FilterTable separable(const std::function<double(double)>& g, float radius, int n = 256);
  // Any f(x, y) on [-r, r]²: ny rows of nx bins each.
  static FilterTable general(const std::function<double(double, double)>& f, float radius, int nx = 64, int ny = 64);

  // The point for u ∈ [0,1)² and its density (per unit area); p lies in [-r, r]².
  Vec2 sample(Vec2 u, float* pdf) const {
    float sy = u.y * float(ny_);
    int j = std::min(int(sy), ny_ - 1);
    float y0 = y_edges_[j], y1 = y_edges_[j + 1];
    float y = y0 + (sy - float(j)) * (y1 - y0);
    const size_t row = size_t(j) * size_t(row_stride_);
    float sx = u.x * float(nx_);
    int i = std::min(int(sx), nx_ - 1);
    const float* xe = &x_edges_[row * size_t(nx_ + 1)];
    float xa = xe[i], xb = xe[i + 1];
    float x = xa + (sx - float(i)) * (xb - xa);
    *pdf = y_density_[j] * x_density_[row * size_t(nx_) + size_t(i)];
    return {std::min(x, xb), std::min(y, y1)};  // rounding in the lerp stays inside the bin
  }
  // The density sample() draws from, at p (0 outside the support).
  float pdf(Vec2 p) const;
  // The probability that sample() lands in [lo.x, hi.x] × [lo.y, hi.y], exactly (for tests).
  double probability(Vec2 lo, Vec2 hi) const;
  // ∫ f over the support, by the midpoint rule on the construction grid (for normalising weights).
  double integral() const { return integral_; }
  float radius() const { return radius_; }

 private:
  // Edges of n equal-mass bins of the piecewise-constant density `fine` (m cells over [-r, r]).
  // The probability of [a, b] under n equal-mass bins with these edges.
  static double interval_probability(const float* edges, int n, double a, double b);
  static std::vector<float> equal_mass_edges(const std::vector<double>& fine, float radius, int n);
  void set_densities();
  int nx_ = 1, ny_ = 1;
  int row_stride_ = 0;  // 0: one conditional row shared by all (separable), 1: a row per y bin
  float radius_ = 0.5f;
  std::vector<float> y_edges_, x_edges_;  // ny + 1; (rows) × (nx + 1)
  std::vector<float> y_density_, x_density_;  // (1/n) / bin width
  double integral_ = 0;
};

}  // namespace sweep
