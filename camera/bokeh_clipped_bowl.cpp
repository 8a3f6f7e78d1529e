// Bokeh "clipped_bowl": the paper's Eq. (14), an attenuator that approximates the bowl by clipping
// it at full transmission: τ(r) = min(α·B(r), 1) with B(r) = 1/(2√(1 − r²)) on the unit disc (the
// spec's R/(2√(R² − r²)) with R = 1).
// Parameter: "alpha" (default 0.5), in (0, 2]; α >= 2 clips everywhere and gives the disc.
// τ reaches 1 at r_c = √(1 − α²/4). Transmitted fraction η = α − α²/4 (0.4375 at α = ½): the
// bowl part gives α(1 − α/2), the fully open annulus α²/4.
// Radial CDF: F(r) = α(1 − √(1 − r²))/η for r <= r_c, then (α(1 − α/2) + r² − r_c²)/η. Its inverse
// is the exact sampler: a mixture of the inner bowl and the uniform annulus.
#include "renderer/base/bokeh.h"

namespace sweep {
namespace {

class ClippedBowlBokeh final : public Bokeh {
 public:
  explicit ClippedBowlBokeh(double alpha)
      : alpha_(alpha), rc2_(1 - alpha * alpha / 4), eta_(alpha - alpha * alpha / 4),
        inner_mass_(alpha * (1 - alpha / 2)) {}
  std::string name() const override { return "clipped_bowl"; }
  BokehSample sample(Vec2 u) const override {
    double xi = u.x * eta_, r2;
    if (xi < inner_mass_) {
      double c = 1 - xi / alpha_;  // √(1 − r²) on the bowl part
      r2 = 1 - c * c;
    } else {
      r2 = rc2_ + (xi - inner_mass_);
    }
    float r = float(std::sqrt(std::clamp(r2, 0.0, 1.0))), phi = 2 * kPi * u.y;
    return {{r * std::cos(phi), r * std::sin(phi)}, float(eta_)};
  }
  double density(Vec2 p) const override {
    double r2 = double(p.x) * p.x + double(p.y) * p.y;
    if (r2 > 1) return 0;
    double tau = r2 >= rc2_ ? 1.0 : std::min(1.0, alpha_ / (2 * std::sqrt(1 - r2)));
    return tau / (kPiD * eta_);
  }
  double efficiency() const override { return eta_; }
  bool radially_symmetric() const override { return true; }
  double radial_cdf(double r) const override {
    r = std::clamp(r, 0.0, 1.0);
    double r2 = r * r;
    if (r2 <= rc2_) return alpha_ * (1 - std::sqrt(1 - r2)) / eta_;
    return std::min(1.0, (inner_mass_ + r2 - rc2_) / eta_);
  }
  // Along a chord of half-length h = √(1 − d²): the bowl part (|x| <= x_c = √(r_c² − d²)) gives
  // α·asin(x/h)/(2πη), the open annulus beyond it 1/(πη) per unit length.
  bool has_chord() const override { return true; }
  double chord_integral(double d, double x) const override {
    const double h = std::sqrt(std::max(0.0, 1 - d * d)), xc = std::sqrt(std::max(0.0, rc2_ - d * d));
    if (h <= 0) return 0;
    const double a = std::min(std::abs(x), h);
    const double v = alpha_ * std::asin(std::min(a, xc) / h) / (2 * kPiD * eta_) + std::max(0.0, a - xc) / (kPiD * eta_);
    return std::copysign(v, x);
  }
  double chord_inverse(double d, double v) const override {
    const double h = std::sqrt(std::max(0.0, 1 - d * d)), xc = std::sqrt(std::max(0.0, rc2_ - d * d));
    const double a = std::abs(v), vc = alpha_ * std::asin(h > 0 ? xc / h : 0) / (2 * kPiD * eta_);
    const double x = a <= vc ? h * std::sin(std::min(kPiD / 2, a * 2 * kPiD * eta_ / alpha_)) : std::min(h, xc + (a - vc) * kPiD * eta_);
    return std::copysign(x, v);
  }
  json describe() const override {
    return {{"type", name()}, {"alpha", alpha_}, {"efficiency", eta_}, {"clip_radius", std::sqrt(rc2_)}};
  }

 private:
  double alpha_, rc2_, eta_, inner_mass_;
};

BokehRegistry::Registration reg("clipped_bowl", [](Params& p) {
  double alpha = p.get_number("alpha", 0.5, Range{0, 2, true, false});
  return std::make_unique<ClippedBowlBokeh>(alpha);
});
// `--bokeh clipped_bowl:VALUE` sets "alpha".
BokehSpelling spelling("clipped_bowl", "alpha", SpellingValue::Number);

}  // namespace
}  // namespace sweep
