// Warps from the unit square to the domains the renderer samples, each with its density, and
// piecewise-constant 1D/2D distributions for tabulated functions (image bokehs, environment maps).
#pragma once
#include <span>
#include <vector>

#include "renderer/math.h"

namespace sweep {

// Uniform on the unit disc, Shirley-Chiu concentric map (low distortion keeps stratification).
Vec2 sample_disk_concentric(Vec2 u);
// Cosine-weighted hemisphere around +z; pdf = cosθ/π.
Vec3 sample_cosine_hemisphere(Vec2 u);
inline float cosine_hemisphere_pdf(float cos_theta) { return std::max(0.f, cos_theta) * kInvPi; }
Vec3 sample_uniform_sphere(Vec2 u);
constexpr float uniform_sphere_pdf() { return kInv4Pi; }
// Uniform in the cone of directions within cos_max of +z; pdf = 1 / (2π(1 − cos_max)).
Vec3 sample_uniform_cone(Vec2 u, float cos_max);
// Barycentrics (b0, b1) uniform over a triangle (Heitz 2019's low-distortion map).
Vec2 sample_uniform_triangle(Vec2 u);
// 1D tent on [-r, r] by its inverse CDF (the pixel filters are in renderer/pixel_filter.h).
float sample_tent(float u, float r);

// The balance-free power heuristic (β = 2) of Veach's multiple importance sampling.
inline float power_heuristic(float fpdf, float gpdf) {
  float f = fpdf * fpdf, g = gpdf * gpdf;
  return f + g > 0 ? f / (f + g) : 0.f;
}

// Piecewise-constant density over [0,1) with n equal bins, proportional to |f|.
class Distribution1D {
 public:
  Distribution1D() = default;
  explicit Distribution1D(std::span<const float> f);
  size_t size() const { return func_.size(); }
  double integral() const { return integral_; }  // ∫ f over [0,1)
  // Continuous sample in [0,1); pdf is the density there; offset the bin index.
  float sample_continuous(float u, float* pdf, int* offset = nullptr) const;
  int sample_discrete(float u, float* pmf = nullptr, float* u_remapped = nullptr) const;
  float pmf(int i) const { return integral_ > 0 ? pmf_[i] : 0.f; }
  float pdf(float x) const;

 private:
  std::vector<double> func_, cdf_, inv_width_;
  std::vector<float> pmf_;
  double integral_ = 0;
};

// Piecewise-constant density over [0,1)² from an nu × nv table (row-major, v rows).
class Distribution2D {
 public:
  Distribution2D() = default;
  Distribution2D(std::span<const float> f, int nu, int nv);
  // The cell (column, row) the sample was drawn in, if asked: recomputing it from the float point
  // can round into a neighbour.
  Vec2 sample(Vec2 u, float* pdf, int* cell_u = nullptr, int* cell_v = nullptr) const;
  float pdf(Vec2 p) const;
  double integral() const { return marginal_.integral(); }

 private:
  std::vector<Distribution1D> conditional_;
  Distribution1D marginal_;
};

}  // namespace sweep
