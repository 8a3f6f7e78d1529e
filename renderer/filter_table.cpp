#include "renderer/filter_table.h"

#include <algorithm>
#include <cmath>

namespace sweep {

std::vector<float> FilterTable::equal_mass_edges(const std::vector<double>& fine, float radius, int n) {
  const size_t m = fine.size();
  const double h = 2.0 * radius / double(m);
  std::vector<double> cdf(m + 1, 0.0);
  for (size_t c = 0; c < m; ++c) cdf[c + 1] = cdf[c] + fine[c];
  const double total = cdf[m];
  std::vector<float> edges(size_t(n) + 1);
  if (!(total > 0)) {  // nothing to importance-sample: uniform (the caller's weights are then 0)
    for (int k = 0; k <= n; ++k) edges[size_t(k)] = float(-radius + 2.0 * radius * k / n);
    return edges;
  }
  // The support's ends are the first and last cells with mass, so no bin spends samples where
  // the filter is 0 beyond them (a radial filter's corners).
  size_t first = 0, last = m;
  while (fine[first] == 0) ++first;
  while (fine[last - 1] == 0) --last;
  edges[0] = float(-radius + h * double(first));
  edges[size_t(n)] = float(-radius + h * double(last));
  size_t c = first;
  for (int k = 1; k < n; ++k) {
    const double target = total * k / n;
    while (c + 1 < last && cdf[c + 1] <= target) ++c;
    const double t = fine[c] > 0 ? (target - cdf[c]) / fine[c] : 0.0;
    edges[size_t(k)] = float(-radius + h * (double(c) + std::clamp(t, 0.0, 1.0)));
  }
  // Float rounding may make neighbours equal where the filter is steep; a bin of zero width would
  // have an infinite density, so nudge each edge to above the one before it.
  for (int k = 1; k <= n; ++k)
    if (!(edges[size_t(k)] > edges[size_t(k) - 1])) edges[size_t(k)] = std::nextafter(edges[size_t(k) - 1], 1e30f);
  return edges;
}

void FilterTable::set_densities() {
  y_density_.resize(size_t(ny_));
  for (int j = 0; j < ny_; ++j) y_density_[size_t(j)] = float(1.0 / (double(ny_) * (double(y_edges_[j + 1]) - y_edges_[j])));
  const size_t rows = x_edges_.size() / size_t(nx_ + 1);
  x_density_.resize(rows * size_t(nx_));
  for (size_t r = 0; r < rows; ++r)
    for (int i = 0; i < nx_; ++i) {
      const float* e = &x_edges_[r * size_t(nx_ + 1)];
      x_density_[r * size_t(nx_) + size_t(i)] = float(1.0 / (double(nx_) * (double(e[i + 1]) - e[i])));
    }
}

FilterTable FilterTable::separable(const std::function<double(double)>& g, float radius, int n) {
  // 64 construction cells per bin: the staircase's steps are the mean of |g| over each bin to
  // well below the variation of g inside a bin, which is what the weights absorb anyway.
  const int m = 64 * n;
  const double h = 2.0 * radius / m;
  std::vector<double> fine(static_cast<size_t>(m));
  double signed_sum = 0;
  for (int c = 0; c < m; ++c) {
    double v = g(-radius + (c + 0.5) * h);
    fine[size_t(c)] = std::abs(v);
    signed_sum += v * h;
  }
  FilterTable t;
  t.nx_ = t.ny_ = n;
  t.row_stride_ = 0;
  t.radius_ = radius;
  t.y_edges_ = equal_mass_edges(fine, radius, n);
  t.x_edges_ = t.y_edges_;
  t.integral_ = signed_sum * signed_sum;
  t.set_densities();
  return t;
}

FilterTable FilterTable::general(const std::function<double(double, double)>& f, float radius, int nx, int ny) {
  const int m = 512;  // construction grid per axis
  const double h = 2.0 * radius / m;
  std::vector<double> marginal(size_t(m), 0.0);
  double signed_sum = 0;
  for (int b = 0; b < m; ++b)
    for (int a = 0; a < m; ++a) {
      double v = f(-radius + (a + 0.5) * h, -radius + (b + 0.5) * h);
      marginal[size_t(b)] += std::abs(v);
      signed_sum += v * h * h;
    }
  FilterTable t;
  t.nx_ = nx;
  t.ny_ = ny;
  t.row_stride_ = 1;
  t.radius_ = radius;
  t.y_edges_ = equal_mass_edges(marginal, radius, ny);
  t.x_edges_.reserve(size_t(ny) * size_t(nx + 1));
  std::vector<double> row(static_cast<size_t>(m));
  for (int j = 0; j < ny; ++j) {
    // The row's conditional: |f| integrated over the row's y extent at 16 midpoints (any positive
    // function would sample exactly; this one makes the weights nearly constant).
    const double y0 = t.y_edges_[j], y1 = t.y_edges_[j + 1];
    for (int a = 0; a < m; ++a) {
      double s = 0, x = -radius + (a + 0.5) * h;
      for (int k = 0; k < 16; ++k) s += std::abs(f(x, y0 + (k + 0.5) / 16 * (y1 - y0)));
      row[size_t(a)] = s;
    }
    auto e = equal_mass_edges(row, radius, nx);
    t.x_edges_.insert(t.x_edges_.end(), e.begin(), e.end());
  }
  t.integral_ = signed_sum;
  t.set_densities();
  return t;
}

double FilterTable::interval_probability(const float* e, int n, double a, double b) {
  // The CDF is piecewise linear between the edges, rising 1/n per bin.
  auto cdf = [&](double x) {
    if (x <= e[0]) return 0.0;
    if (x >= e[n]) return 1.0;
    int i = int(std::upper_bound(e, e + n + 1, float(x)) - e) - 1;
    i = std::clamp(i, 0, n - 1);
    return (i + std::clamp((x - e[i]) / (double(e[i + 1]) - e[i]), 0.0, 1.0)) / n;
  };
  return std::max(0.0, cdf(b) - cdf(a));
}

double FilterTable::probability(Vec2 lo, Vec2 hi) const {
  if (row_stride_ == 0)
    return interval_probability(y_edges_.data(), ny_, lo.y, hi.y) * interval_probability(x_edges_.data(), nx_, lo.x, hi.x);
  double p = 0;
  for (int j = 0; j < ny_; ++j) {
    const double a = std::max<double>(lo.y, y_edges_[j]), b = std::min<double>(hi.y, y_edges_[j + 1]);
    if (b <= a) continue;
    const double py = (b - a) / (double(y_edges_[j + 1]) - y_edges_[j]) / ny_;
    p += py * interval_probability(&x_edges_[size_t(j) * size_t(nx_ + 1)], nx_, lo.x, hi.x);
  }
  return p;
}

float FilterTable::pdf(Vec2 p) const {
  if (!(p.y >= y_edges_.front() && p.y <= y_edges_.back())) return 0;
  int j = int(std::upper_bound(y_edges_.begin(), y_edges_.end(), p.y) - y_edges_.begin()) - 1;
  j = std::clamp(j, 0, ny_ - 1);
  const size_t row = size_t(j) * size_t(row_stride_);
  const float* e = &x_edges_[row * size_t(nx_ + 1)];
  if (!(p.x >= e[0] && p.x <= e[nx_])) return 0;
  int i = int(std::upper_bound(e, e + nx_ + 1, p.x) - e) - 1;
  i = std::clamp(i, 0, nx_ - 1);
  return y_density_[size_t(j)] * x_density_[row * size_t(nx_) + size_t(i)];
}

}  // namespace sweep
