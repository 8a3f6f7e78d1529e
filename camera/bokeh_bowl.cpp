// Bokeh "bowl": the paper's ideal bowl B(r) ∝ 1/√(1 − r²) (Eq. 11 in unit-disc coordinates), whose
// 2D Fourier transform is a sinc, making the focus-sweep MTF independent of depth and motion for
// an infinite exposure. No parameters.
// Normalised density 1/(2π√(1 − r²)); radial CDF F(r) = 1 − √(1 − r²), so the exact sampler is
// r = √(ξ(2 − ξ)) for ξ uniform. No light is lost (the light is redistributed): efficiency 1.
// ξ = ρ² of a concentric-map disc point (uniform in [0, 1), independent of its angle), so the
// sample is that point scaled by r/ρ = √(2 − ρ²): compact strata, as for the disc.
#include "renderer/base/bokeh.h"
#include "renderer/sampling.h"

namespace sweep {
namespace {

class BowlBokeh final : public Bokeh {
 public:
  std::string name() const override { return "bowl"; }
  BokehSample sample(Vec2 u) const override {
    Vec2 d = sample_disk_concentric(u);
    float rho2 = d.x * d.x + d.y * d.y;
    float k = std::sqrt(std::max(0.f, 2 - rho2));
    return {{d.x * k, d.y * k}, 1.f};
  }
  double density(Vec2 p) const override {
    double r2 = double(p.x) * p.x + double(p.y) * p.y;
    // The rim itself (r = 1) carries infinite density; report it as such rather than as zero.
    if (r2 > 1) return 0;
    return r2 == 1 ? std::numeric_limits<double>::infinity() : 1 / (2 * kPiD * std::sqrt(1 - r2));
  }
  double efficiency() const override { return 1; }
  bool radially_symmetric() const override { return true; }
  double radial_cdf(double r) const override {
    r = std::clamp(r, 0.0, 1.0);
    return 1 - std::sqrt(1 - r * r);
  }
  // Along a chord of half-length h = √(1 − d²), 1 − r² = h² − x²: the density 1/(2π√(h² − x²))
  // integrates to asin(x/h)/(2π).
  bool has_chord() const override { return true; }
  double chord_integral(double d, double x) const override {
    const double h = std::sqrt(std::max(0.0, 1 - d * d));
    return h > 0 ? std::asin(std::clamp(x / h, -1.0, 1.0)) / (2 * kPiD) : 0;
  }
  double chord_inverse(double d, double v) const override {
    const double h = std::sqrt(std::max(0.0, 1 - d * d));
    return h * std::sin(std::clamp(2 * kPiD * v, -kPiD / 2, kPiD / 2));
  }
};

BokehRegistry::Registration reg("bowl", [](Params&) { return std::make_unique<BowlBokeh>(); });

}  // namespace
}  // namespace sweep
