#include "camera/radial_pixel_mass.h"

#include <algorithm>
#include <cmath>

#include "camera/disc_area.h"

namespace sweep {

RadialAnnuli::RadialAnnuli(const Bokeh& b, int cdf_steps) : bokeh_(&b) {
  cdf_radii_.resize(cdf_steps + 1);
  cdf_radii_[0] = 0;
  cdf_radii_[cdf_steps] = 1;
  for (int k = 1; k < cdf_steps; ++k) {
    double target = double(k) / cdf_steps, lo = 0, hi = 1;
    for (int it = 0; it < 60; ++it) {  // bisection: F is monotone, no derivative needed
      double mid = 0.5 * (lo + hi);
      (b.radial_cdf(mid) < target ? lo : hi) = mid;
    }
    cdf_radii_[k] = 0.5 * (lo + hi);
  }
}

RadialAnnuli::Scaled RadialAnnuli::at_radius(double rho, double max_step_px, int max_radius_steps) const {
  int n_r = std::clamp(int(std::ceil(rho / max_step_px)), 1, max_radius_steps);
  std::vector<double> u(cdf_radii_);
  for (int k = 1; k < n_r; ++k) u.push_back(double(k) / n_r);
  std::sort(u.begin(), u.end());
  // Drop radii closer than 1e-12 (relative): they would make zero-area annuli.
  std::vector<double> uu;
  for (double v : u)
    if (uu.empty() || v - uu.back() > 1e-12) uu.push_back(v);
  if (uu.back() < 1) uu.push_back(1);
  uu.back() = 1;
  Scaled s;
  double f_prev = 0;
  s.radius.push_back(0);
  for (size_t k = 1; k < uu.size(); ++k) {
    double f = k + 1 == uu.size() ? 1.0 : bokeh_->radial_cdf(uu[k]);
    double area = kPiD * (uu[k] * uu[k] - uu[k - 1] * uu[k - 1]) * rho * rho;
    double d = std::max(0.0, f - f_prev) / area;
    f_prev = f;
    // Merge with the previous annulus when the densities agree (to rounding).
    if (!s.density.empty() && std::abs(d - s.density.back()) <= 1e-9 * std::max(d, s.density.back())) {
      s.radius.back() = uu[k] * rho;
      continue;
    }
    s.density.push_back(d);
    s.radius.push_back(uu[k] * rho);
  }
  return s;
}

double radial_pixel_mass(const RadialAnnuli::Scaled& a, double x0, double x1, double y0, double y1) {
  double nx = std::max({x0, -x1, 0.0}), ny = std::max({y0, -y1, 0.0});  // nearest-point offsets
  double dmin = std::sqrt(nx * nx + ny * ny);
  double fx = std::max(std::abs(x0), std::abs(x1)), fy = std::max(std::abs(y0), std::abs(y1));
  double dmax = std::sqrt(fx * fx + fy * fy);
  const auto& r = a.radius;
  size_t K = a.density.size();
  if (dmin >= r[K]) return 0;
  double full = (x1 - x0) * (y1 - y0);
  // Annulus k spans [r[k], r[k+1]]; find those containing dmin and dmax.
  size_t k_lo = size_t(std::upper_bound(r.begin(), r.end(), dmin) - r.begin()) - 1;
  size_t k_hi = std::min(K - 1, size_t(std::upper_bound(r.begin(), r.end(), dmax) - r.begin()) - 1);
  if (k_lo == k_hi && dmax <= r[k_hi + 1]) return full * a.density[k_lo];
  // Σ_k density_k · (area(disc r[k+1] ∩ P) − area(disc r[k] ∩ P)).
  auto area_within = [&](double radius) {
    if (radius <= dmin) return 0.0;
    if (radius >= dmax) return full;
    return disc_rect_area(radius, x0, x1, y0, y1);
  };
  double mass = 0, inner = area_within(r[k_lo]);
  for (size_t k = k_lo; k <= k_hi; ++k) {
    double outer = area_within(r[k + 1]);
    mass += a.density[k] * (outer - inner);
    inner = outer;
  }
  return mass;
}

}  // namespace sweep
