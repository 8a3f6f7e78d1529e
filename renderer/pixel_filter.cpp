#include "renderer/pixel_filter.h"

#include <cmath>

namespace sweep {
namespace {

double mitchell_1d(double x, double b, double c) {
  x = std::abs(x);
  if (x <= 1) return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) / 6;
  if (x <= 2) return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x + (8 * b + 24 * c)) / 6;
  return 0;
}

// sin(πx) in float for any x, by reduction to t = x − round(x) ∈ [−½, ½] (sin(π(t + k)) =
// (−1)^k sin(πt)) and the Taylor series of sin(πt) to t¹¹ (truncation below 6e-8 on that
// interval, float rounding above it): libm's sinf costs ~20 ns a call, and the Lanczos filter needs
// two per axis per camera sample.
float sin_pi(float x) {
  const float k = std::nearbyint(x);
  const float t = x - k, t2 = t * t;
  constexpr double p = kPiD;
  constexpr float c1 = float(p), c3 = float(-p * p * p / 6), c5 = float(p * p * p * p * p / 120),
                  c7 = float(-p * p * p * p * p * p * p / 5040), c9 = float(p * p * p * p * p * p * p * p * p / 362880),
                  c11 = float(-p * p * p * p * p * p * p * p * p * p * p / 39916800);
  const float s = t * (c1 + t2 * (c3 + t2 * (c5 + t2 * (c7 + t2 * (c9 + t2 * c11)))));
  return (int64_t(k) & 1) ? -s : s;
}

double sinc(double x) {
  if (std::abs(x) < 1e-5) return 1 - kPiD * kPiD * x * x / 6;
  return std::sin(kPiD * x) / (kPiD * x);
}

}  // namespace

const char* PixelFilter::name(FilterType t) {
  switch (t) {
    case FilterType::Box: return "box";
    case FilterType::Tent: return "tent";
    case FilterType::Gaussian: return "gaussian";
    case FilterType::GaussianPbrt: return "gaussian_pbrt";
    case FilterType::Mitchell: return "mitchell";
    case FilterType::Lanczos: return "lanczos";
  }
  return "?";
}

double PixelFilter::g(double x) const {
  const double r = p_.radius;
  if (std::abs(x) > r) return 0;
  switch (p_.type) {
    case FilterType::Box: return 1;
    case FilterType::Tent: return 1 - std::abs(x) / r;
    case FilterType::Gaussian: return std::exp(-x * x / (2.0 * p_.sigma * p_.sigma));
    case FilterType::GaussianPbrt: {
      const double k = 1 / (2.0 * p_.sigma * p_.sigma);
      return std::max(0.0, std::exp(-x * x * k) - std::exp(-r * r * k));
    }
    case FilterType::Mitchell: return mitchell_1d(2 * x / r, p_.b, p_.c);
    case FilterType::Lanczos: return sinc(x) * sinc(x / p_.tau);
  }
  return 0;
}

float PixelFilter::gf(float x) const {
  // The same functions as g(), in float: this runs once per axis per camera sample. (The table
  // only ever returns |x| ≤ r, so no support test.)
  switch (p_.type) {
    case FilterType::Gaussian: return std::exp(-x * x * gauss_k_);
    case FilterType::GaussianPbrt: return std::max(0.f, std::exp(-x * x * gauss_k_) - gauss_at_r_);
    case FilterType::Mitchell: {
      const float b = p_.b, c = p_.c, t = std::abs(2 * x / p_.radius);
      if (t <= 1) return ((12 - 9 * b - 6 * c) * t * t * t + (-18 + 12 * b + 6 * c) * t * t + (6 - 2 * b)) * (1.f / 6);
      if (t <= 2) return ((-b - 6 * c) * t * t * t + (6 * b + 30 * c) * t * t + (-12 * b - 48 * c) * t + (8 * b + 24 * c)) * (1.f / 6);
      return 0;
    }
    case FilterType::Lanczos: {
      // sinc(x)·sinc(x/τ) = sin(πx)·sin(πx/τ)·τ / (πx)², with its limit 1 at 0.
      const float px = kPi * x;
      if (std::abs(px) < 1e-3f) return 1 - px * px * (1 + 1 / (p_.tau * p_.tau)) / 6;
      return sin_pi(x) * sin_pi(x / p_.tau) * p_.tau / (px * px);
    }
    default: return 1;
  }
}

PixelFilter::PixelFilter(const FilterParams& p) : p_(p) {
  gauss_k_ = float(1 / (2.0 * p.sigma * p.sigma));
  gauss_at_r_ = float(std::exp(-double(p.radius) * p.radius / (2.0 * p.sigma * p.sigma)));
  if (p.type == FilterType::Box || p.type == FilterType::Tent) return;
  table_ = FilterTable::separable([this](double x) { return g(x); }, p.radius);
  inv_integral_ = float(1 / table_.integral());
}

double PixelFilter::integral() const {
  const double r = p_.radius;
  if (p_.type == FilterType::Box) return 4 * r * r;
  if (p_.type == FilterType::Tent) return r * r;
  return table_.integral();
}

float PixelFilter::pdf(Vec2 p) const {
  const float r = p_.radius;
  if (std::abs(p.x) > r || std::abs(p.y) > r) return 0;
  if (p_.type == FilterType::Box) return 1 / (4 * r * r);
  if (p_.type == FilterType::Tent) return (1 - std::abs(p.x) / r) / r * (1 - std::abs(p.y) / r) / r;
  return table_.pdf(p);
}

json PixelFilter::describe() const {
  json j = {{"type", name(p_.type)}, {"radius", p_.radius}};
  if (p_.type == FilterType::Gaussian || p_.type == FilterType::GaussianPbrt) j["sigma"] = p_.sigma;
  if (p_.type == FilterType::Mitchell) j["b"] = p_.b, j["c"] = p_.c;
  if (p_.type == FilterType::Lanczos) j["tau"] = p_.tau;
  return j;
}

}  // namespace sweep
