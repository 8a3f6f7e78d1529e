#include "renderer/sampling.h"

#include <algorithm>
#include <numeric>

namespace sweep {

Vec2 sample_disk_concentric(Vec2 u) {
  float ox = 2 * u.x - 1, oy = 2 * u.y - 1;
  if (ox == 0 && oy == 0) return {0, 0};
  float r, th;
  if (std::abs(ox) > std::abs(oy)) {
    r = ox;
    th = (kPi / 4) * (oy / ox);
  } else {
    r = oy;
    th = kPi / 2 - (kPi / 4) * (ox / oy);
  }
  return {r * std::cos(th), r * std::sin(th)};
}

Vec3 sample_cosine_hemisphere(Vec2 u) {
  Vec2 d = sample_disk_concentric(u);
  float z = safe_sqrt(1 - d.x * d.x - d.y * d.y);
  return {d.x, d.y, z};
}

Vec3 sample_uniform_sphere(Vec2 u) {
  float z = 1 - 2 * u.x, r = safe_sqrt(1 - z * z), phi = 2 * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Vec3 sample_uniform_cone(Vec2 u, float cos_max) {
  float c = (1 - u.x) + u.x * cos_max, s = safe_sqrt(1 - c * c), phi = 2 * kPi * u.y;
  return {s * std::cos(phi), s * std::sin(phi), c};
}

Vec2 sample_uniform_triangle(Vec2 u) {
  float b0, b1;
  if (u.x < u.y) {
    b0 = u.x / 2;
    b1 = u.y - b0;
  } else {
    b1 = u.y / 2;
    b0 = u.x - b1;
  }
  return {b0, b1};
}

float sample_tent(float u, float r) {
  // Inverse CDF of the unit tent on [-1,1], scaled.
  if (u < 0.5f) return r * (-1 + std::sqrt(2 * u));
  return r * (1 - std::sqrt(2 - 2 * u));
}

Distribution1D::Distribution1D(std::span<const float> f) : func_(f.size()), cdf_(f.size() + 1) {
  size_t n = f.size();
  for (size_t i = 0; i < n; ++i) func_[i] = std::abs(double(f[i]));
  cdf_[0] = 0;
  for (size_t i = 0; i < n; ++i) cdf_[i + 1] = cdf_[i] + func_[i] / double(n);
  integral_ = cdf_[n];
  if (integral_ == 0) {
    for (size_t i = 1; i <= n; ++i) cdf_[i] = double(i) / double(n);
  } else {
    for (size_t i = 1; i <= n; ++i) cdf_[i] /= integral_;
  }
  // Tabulated so that a discrete sample on the hot path (light and triangle choice) divides
  // nothing.
  pmf_.resize(n);
  inv_width_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    pmf_[i] = integral_ > 0 ? float(func_[i] / (integral_ * double(n))) : 1.f / float(n);
    double w = cdf_[i + 1] - cdf_[i];
    inv_width_[i] = w > 0 ? 1 / w : 0;
  }
}

float Distribution1D::sample_continuous(float u, float* pdf, int* offset) const {
  size_t n = func_.size();
  size_t o = std::upper_bound(cdf_.begin(), cdf_.end(), double(u)) - cdf_.begin();
  o = std::clamp<size_t>(o, 1, n) - 1;
  if (offset) *offset = int(o);
  double du = u - cdf_[o];
  if (cdf_[o + 1] - cdf_[o] > 0) du /= (cdf_[o + 1] - cdf_[o]);
  if (pdf) *pdf = integral_ > 0 ? float(func_[o] / integral_) : 1.f;
  return std::min(float((double(o) + du) / double(n)), kOneMinusEpsilon);
}

int Distribution1D::sample_discrete(float u, float* pmf_out, float* u_remapped) const {
  size_t n = func_.size();
  if (n == 1) {  // one light, one triangle: the common case on the hot path
    if (pmf_out) *pmf_out = 1;
    if (u_remapped) *u_remapped = u;
    return 0;
  }
  size_t o = std::upper_bound(cdf_.begin(), cdf_.end(), double(u)) - cdf_.begin();
  o = std::clamp<size_t>(o, 1, n) - 1;
  if (pmf_out) *pmf_out = pmf_[o];
  if (u_remapped) *u_remapped = std::min(float((u - cdf_[o]) * inv_width_[o]), kOneMinusEpsilon);
  return int(o);
}

float Distribution1D::pdf(float x) const {
  if (x < 0 || x >= 1 || integral_ == 0) return 0;
  size_t i = std::min(size_t(x * func_.size()), func_.size() - 1);
  return float(func_[i] / integral_);
}

Distribution2D::Distribution2D(std::span<const float> f, int nu, int nv) {
  std::vector<float> marg(nv);
  conditional_.reserve(nv);
  for (int v = 0; v < nv; ++v) {
    conditional_.emplace_back(f.subspan(size_t(v) * nu, nu));
    marg[v] = float(conditional_.back().integral());
  }
  marginal_ = Distribution1D(marg);
}

Vec2 Distribution2D::sample(Vec2 u, float* pdf, int* cell_u, int* cell_v) const {
  float p0, p1;
  int v, c;
  float y = marginal_.sample_continuous(u.y, &p0, &v);
  float x = conditional_[v].sample_continuous(u.x, &p1, &c);
  if (pdf) *pdf = p0 * p1;
  if (cell_u) *cell_u = c;
  if (cell_v) *cell_v = v;
  return {x, y};
}

float Distribution2D::pdf(Vec2 p) const {
  if (p.x < 0 || p.x >= 1 || p.y < 0 || p.y >= 1) return 0;
  int v = std::min(int(p.y * conditional_.size()), int(conditional_.size()) - 1);
  return marginal_.pdf(p.y) * conditional_[v].pdf(p.x);
}

}  // namespace sweep
