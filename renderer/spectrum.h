// Spectral quantities carried by a path: hero-wavelength sampling (Wilkie et al. 2014) with four
// wavelengths a path over 360-830 nm, and the spectra materials and emitters are made of.
#pragma once
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "renderer/math.h"
#include "renderer/rgb2spec_pbrt.h"

namespace sweep {

constexpr float kLambdaMin = 360.f, kLambdaMax = 830.f;
constexpr int kNumWavelengths = 4;
// ∫ ȳ(λ) dλ over the embedded CIE table (1 nm steps), computed at start-up.
double cie_y_integral();

struct SampledSpectrum {
  std::array<float, kNumWavelengths> v{};
  SampledSpectrum() = default;
  explicit SampledSpectrum(float c) { v.fill(c); }
  float& operator[](int i) { return v[i]; }
  float operator[](int i) const { return v[i]; }
#define SWEEP_SPEC_OP(op)                                                                   \
  SampledSpectrum operator op(const SampledSpectrum& o) const {                             \
    SampledSpectrum r;                                                                      \
    for (int i = 0; i < kNumWavelengths; ++i) r.v[i] = v[i] op o.v[i];                      \
    return r;                                                                               \
  }                                                                                         \
  SampledSpectrum& operator op##=(const SampledSpectrum& o) {                               \
    for (int i = 0; i < kNumWavelengths; ++i) v[i] op## = o.v[i];                           \
    return *this;                                                                           \
  }
  SWEEP_SPEC_OP(+)
  SWEEP_SPEC_OP(-)
  SWEEP_SPEC_OP(*)
#undef SWEEP_SPEC_OP
  SampledSpectrum operator*(float s) const {
    SampledSpectrum r;
    for (int i = 0; i < kNumWavelengths; ++i) r.v[i] = v[i] * s;
    return r;
  }
  SampledSpectrum& operator*=(float s) {
    for (auto& x : v) x *= s;
    return *this;
  }
  // Division that maps 0/0 to 0 (a terminated wavelength has zero pdf and zero value).
  SampledSpectrum safe_div(const SampledSpectrum& o) const {
    SampledSpectrum r;
    for (int i = 0; i < kNumWavelengths; ++i) r.v[i] = o.v[i] != 0 ? v[i] / o.v[i] : 0.f;
    return r;
  }
  float max() const { return std::max({v[0], v[1], v[2], v[3]}); }
  float average() const { return (v[0] + v[1] + v[2] + v[3]) / kNumWavelengths; }
  bool is_black() const { return v[0] == 0 && v[1] == 0 && v[2] == 0 && v[3] == 0; }
  bool is_finite() const {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
  }
};
inline SampledSpectrum operator*(float s, const SampledSpectrum& a) { return a * s; }

// Four wavelengths: a hero λ₀ drawn uniformly and three others at equal offsets, wrapped into the
// range (a stratified rotation). pdf is per wavelength; a dispersive event that makes the path
// valid for one wavelength only calls terminate_secondary(), which zeroes the others' pdf and
// reweights the hero so the estimator stays unbiased (pbrt-v4's convention).
struct SampledWavelengths {
  std::array<float, kNumWavelengths> lambda{};
  std::array<float, kNumWavelengths> pdf{};

  static SampledWavelengths sample_uniform(float u) {
    SampledWavelengths w;
    const float span = kLambdaMax - kLambdaMin;
    w.lambda[0] = kLambdaMin + u * span;
    for (int i = 1; i < kNumWavelengths; ++i) {
      float l = w.lambda[0] + i * span / kNumWavelengths;
      w.lambda[i] = l > kLambdaMax ? l - span : l;
    }
    w.pdf.fill(1.f / span);
    return w;
  }
  // The renderer's choice: four wavelengths stratified in [0,1) (u, u + 1/4, ...), each mapped
  // through the visible importance density visible_wavelength_pdf(), so that samples go where the
  // CIE matching functions are large rather than a third of them to the dim ends of 360-830 nm.
  static SampledWavelengths sample_visible(float u);
  bool secondary_terminated() const { return pdf[1] == 0; }
  void terminate_secondary() {
    if (secondary_terminated()) return;
    for (int i = 1; i < kNumWavelengths; ++i) pdf[i] = 0;
    pdf[0] /= kNumWavelengths;
  }
  SampledSpectrum pdf_spectrum() const {
    SampledSpectrum s;
    for (int i = 0; i < kNumWavelengths; ++i) s[i] = pdf[i];
    return s;
  }
};

// p(λ) ∝ 1 / cosh²(0.0072 (λ − 538 nm)) on [kLambdaMin, kLambdaMax], normalised there (the density
// pbrt-v4 samples, after Radziszewski et al. 2009: close to the luminance response, with tails that
// keep every visible wavelength reachable); 0 outside. SampledWavelengths::sample_visible draws from it.
float visible_wavelength_pdf(float lambda);

// A spectral distribution: reflectance, emission or index of refraction.
class Spectrum {
 public:
  virtual ~Spectrum() = default;
  virtual float value(float lambda) const = 0;
  virtual float max_value() const = 0;
  // The values at the sampled wavelengths. Virtual so that a spectrum evaluates all four in one
  // call (SpectrumAt below) rather than through four virtual value() calls on the hot path.
  virtual SampledSpectrum sample(const SampledWavelengths& w) const {
    SampledSpectrum s;
    for (int i = 0; i < kNumWavelengths; ++i) s[i] = value(w.lambda[i]);
    return s;
  }
};

// Base for a final spectrum class: sample() calls the class's own value(), which the compiler
// then inlines (and vectorises where it can) over the four wavelengths.
template <class Derived>
class SpectrumAt : public Spectrum {
 public:
  SampledSpectrum sample(const SampledWavelengths& w) const final {
    const Derived& d = static_cast<const Derived&>(*this);
    SampledSpectrum s;
    for (int i = 0; i < kNumWavelengths; ++i) s[i] = d.Derived::value(w.lambda[i]);
    return s;
  }
};
using SpectrumPtr = std::shared_ptr<const Spectrum>;

SpectrumPtr make_constant_spectrum(float c);
// A reflectance (each component in [0,1]) from linear sRGB: a sigmoid-polynomial spectrum, by the
// exact fit (default) or pbrt-v4's interpolated table (renderer/rgb2spec_pbrt.h).
SpectrumPtr make_rgb_albedo(Vec3 rgb, RgbUpsampling mode = RgbUpsampling::Exact);
// An unbounded non-negative quantity from linear sRGB (scale × a bounded sigmoid spectrum).
SpectrumPtr make_rgb_unbounded(Vec3 rgb, RgbUpsampling mode = RgbUpsampling::Exact);
// An emitter whose colour under the sRGB display is `rgb`: the unbounded spectrum times D65
// normalised to Y = 1, so RGB (1,1,1) emits D65 white of luminance 1.
SpectrumPtr make_rgb_illuminant(Vec3 rgb, RgbUpsampling mode = RgbUpsampling::Exact);
// Planck's law at `kelvin`, normalised to luminance Y = 1, times `scale`.
SpectrumPtr make_blackbody(float kelvin, float scale = 1);
// CIE D65 normalised to luminance Y = 1, times `scale`.
SpectrumPtr make_d65(float scale = 1);
// Piecewise-linear spectrum through (nm, value) pairs, 0 outside.
SpectrumPtr make_piecewise_linear(std::vector<float> nm, std::vector<float> values);

// CIE 1931 observer at λ (linear interpolation of the 1 nm table, renderer/spectral_tables.h;
// 0 outside 360-830 nm).
float cie_x(float lambda);
float cie_y(float lambda);
float cie_z(float lambda);
float cie_d65(float lambda);  // as tabulated (1 at 560 nm)
// Luminance Y of a spectrum (∫ S ȳ / ∫ ȳ), integrated on the CMF table's 1 nm grid.
double spectrum_to_y(const Spectrum& s);
double blackbody(double lambda_nm, double kelvin);

// Monte Carlo estimate of XYZ for one path: each wavelength's value weighted by its CMF and pdf,
// normalised by ∫ȳ so that a constant spectrum 1 gives Y = 1.
Vec3 to_xyz(const SampledSpectrum& L, const SampledWavelengths& w);

}  // namespace sweep
