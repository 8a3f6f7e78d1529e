// Spectral quantities carried by a path: hero-wavelength sampling (Wilkie et al. 2014) with four
// wavelengths a path over 360-830 nm, and the spectra materials and emitters are made of.
#pragma once
#include <immintrin.h>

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

static_assert(kNumWavelengths == 4, "SampledSpectrum holds the wavelengths' values in one __m128");
struct SampledSpectrum {
  // The four values in one SSE register. A struct of four floats is passed and returned as two
  // 8-byte halves (the x86-64 ABI), which the caller joins again through memory: a store-forwarding
  // stall at the return of every virtual eval(), sample() and emitted() on the path. SSE1
  // intrinsics only: plugins include this header, built with whatever flags they choose (the
  // install test builds one without -mavx2).
  __m128 v = _mm_setzero_ps();
  SampledSpectrum() = default;
  explicit SampledSpectrum(float c) : v(_mm_set1_ps(c)) {}
  // An element through a float pointer into the vector (vector types alias their element type).
  float& operator[](int i) { return reinterpret_cast<float*>(&v)[i]; }
  float operator[](int i) const { return reinterpret_cast<const float*>(&v)[i]; }
#define SWEEP_SPEC_OP(op, intrinsic)                                 \
  SampledSpectrum operator op(const SampledSpectrum& o) const {      \
    SampledSpectrum r;                                               \
    r.v = intrinsic(v, o.v);                                         \
    return r;                                                        \
  }                                                                  \
  SampledSpectrum& operator op##=(const SampledSpectrum& o) {        \
    v = intrinsic(v, o.v);                                           \
    return *this;                                                    \
  }
  SWEEP_SPEC_OP(+, _mm_add_ps)
  SWEEP_SPEC_OP(-, _mm_sub_ps)
  SWEEP_SPEC_OP(*, _mm_mul_ps)
#undef SWEEP_SPEC_OP
  SampledSpectrum operator*(float s) const {
    SampledSpectrum r;
    r.v = _mm_mul_ps(v, _mm_set1_ps(s));
    return r;
  }
  SampledSpectrum& operator*=(float s) {
    v = _mm_mul_ps(v, _mm_set1_ps(s));
    return *this;
  }
  // Division that maps 0/0 to 0 (a terminated wavelength has zero pdf and zero value): the
  // quotient where the divisor is not 0 (a NaN divisor too, as `o != 0` says), else 0.
  SampledSpectrum safe_div(const SampledSpectrum& o) const {
    SampledSpectrum r;
    r.v = _mm_and_ps(_mm_cmpneq_ps(o.v, _mm_setzero_ps()), _mm_div_ps(v, o.v));
    return r;
  }
  float max() const { return std::max({(*this)[0], (*this)[1], (*this)[2], (*this)[3]}); }
  float average() const { return ((*this)[0] + (*this)[1] + (*this)[2] + (*this)[3]) / kNumWavelengths; }
  bool is_black() const { return _mm_movemask_ps(_mm_cmpeq_ps(v, _mm_setzero_ps())) == 0xF; }
  bool is_finite() const {
    // |x| < ∞ is false for ±∞ and NaN alike.
    const __m128 abs = _mm_andnot_ps(_mm_set1_ps(-0.f), v);
    return _mm_movemask_ps(_mm_cmplt_ps(abs, _mm_set1_ps(std::numeric_limits<float>::infinity()))) == 0xF;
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
