// Pixel filters (the scene's film.filter) and their importance sampling. A camera sample's offset
// from the pixel centre is drawn with density p and carries the weight f/p (scaled so that its
// expectation is 1); the pixel is the weighted mean Σ wᵢLᵢ / Σ wᵢ of its samples (pbrt-v4's choice,
// see renderer/base/film.h). Box and tent are sampled by their exact inverse CDF, with weight 1;
// the others from a FilterTable (equal-mass piecewise-constant density, exact f/p weights), which
// costs the same few operations for every filter.
//
// Filters, all separable, f(x, y) = g(x)·g(y) on [-r, r]² (x, y in pixels):
//   box            g = 1                                        (r default 0.5)
//   tent           g = 1 − |x|/r                                (r default 1)
//   gaussian       g = exp(−x²/2σ²), truncated at r              (r 1.5, σ 0.5): Sweep's own
//   gaussian_pbrt  g = max(0, G(x) − G(r)), G as above           (r 1.5, σ 0.5): pbrt-v4's "gaussian"
//   mitchell       Mitchell-Netravali cubic of 2|x|/r, B, C      (r 2, B = C = 1/3): pbrt-v4's
//   lanczos        sinc(x)·sinc(x/τ), sinc(x) = sin(πx)/(πx)    (r 4, τ 3): pbrt-v4's "sinc"
// Mitchell and Lanczos have negative lobes: their weights are signed.
#pragma once
#include <string>

#include "renderer/filter_table.h"
#include "renderer/math.h"
#include "renderer/params.h"
#include "renderer/sampling.h"

namespace sweep {

enum class FilterType { Box, Tent, Gaussian, GaussianPbrt, Mitchell, Lanczos };

struct FilterSample {
  Vec2 offset;   // from the pixel centre, pixels
  float weight;  // f/p over ∫f: 1 for box and tent, signed for Mitchell and Lanczos
};

struct FilterParams {
  FilterType type = FilterType::Box;
  float radius = 0.5f;
  float sigma = 0.5f;          // gaussian, gaussian_pbrt
  float b = 1.f / 3, c = 1.f / 3;  // mitchell
  float tau = 3;               // lanczos
};

class PixelFilter {
 public:
  PixelFilter() = default;  // box, radius 0.5
  explicit PixelFilter(const FilterParams& p);
  const FilterParams& params() const { return p_; }
  FilterType type() const { return p_.type; }
  float radius() const { return p_.radius; }
  // The filter's 1D factor g and its value f(x, y) = g(x)·g(y) (not normalised).
  double g(double x) const;
  double evaluate(Vec2 p) const { return g(p.x) * g(p.y); }
  // ∫ f over the support (exact for box and tent, by the table's quadrature otherwise).
  double integral() const;

  FilterSample sample(Vec2 u) const {
    const float r = p_.radius;
    switch (p_.type) {
      case FilterType::Box: return {{(2 * u.x - 1) * r, (2 * u.y - 1) * r}, 1.f};
      case FilterType::Tent: return {{sample_tent(u.x, r), sample_tent(u.y, r)}, 1.f};
      default: {
        float pdf;
        Vec2 p = table_.sample(u, &pdf);
        return {p, float(gf(p.x) * gf(p.y)) * inv_integral_ / pdf};
      }
    }
  }
  // The density sample() draws offsets from.
  float pdf(Vec2 p) const;
  const FilterTable& table() const { return table_; }
  // As the scene file names it.
  static const char* name(FilterType t);
  json describe() const;

 private:
  // g in float, on the sampling path (the table is built with the double g).
  float gf(float x) const;
  FilterParams p_;
  FilterTable table_;
  float inv_integral_ = 1;
  float gauss_k_ = 0, gauss_at_r_ = 0;  // 1/(2σ²); G(r) for gaussian_pbrt
};

}  // namespace sweep
