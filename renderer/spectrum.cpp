#include "renderer/spectrum.h"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "renderer/rgb_to_spectrum.h"
#include "renderer/spectral_tables.h"

namespace sweep {
namespace {

// Linear interpolation of a table of n values at 360 nm, 360 + step, ..., 0 outside (D65 at 5 nm,
// the CMFs at 1 nm).
template <int n, int step>
float table_lookup(const float* t, float lambda) {
  float f = (lambda - kLambdaMin) / float(step);
  if (!(f >= 0) || f > n - 1) return 0;
  int i = std::min(int(f), n - 2);
  float a = f - i;
  return (1 - a) * t[i] + a * t[i + 1];
}

// table_lookup at four wavelengths at once (AVX2 gathers). Emitters and the CMFs are looked up at
// every path vertex and camera sample; the scalar form, one index computation and two dependent
// loads per wavelength, cost ~90 instructions for the four. The same operations as table_lookup,
// lane by lane (the D65 table's 5 nm step is divided by, as there, not multiplied by its inverse).
// Where four wavelengths fall in a table of n values at 360 nm, 360 + step, ...: the lanes inside
// it (all bits set), each lane's index i (0 outside) and its weight a towards entry i + 1.
struct TablePosition4 {
  __m128 inside;
  __m128i i;
  __m128 a;
};
template <int n, int step>
TablePosition4 table_position4(__m128 lambda) {
  const __m128 f = _mm_div_ps(_mm_sub_ps(lambda, _mm_set1_ps(kLambdaMin)), _mm_set1_ps(float(step)));
  // NaN compares false: such a wavelength is outside, as in the scalar form.
  const __m128 inside = _mm_and_ps(_mm_cmp_ps(f, _mm_setzero_ps(), _CMP_GE_OQ), _mm_cmp_ps(f, _mm_set1_ps(float(n - 1)), _CMP_LE_OQ));
  const __m128 fc = _mm_and_ps(inside, f);  // 0 outside, so the reads stay in the table
  const __m128i i = _mm_min_epi32(_mm_cvttps_epi32(fc), _mm_set1_epi32(n - 2));
  return {inside, i, _mm_sub_ps(fc, _mm_cvtepi32_ps(i))};
}

template <int n, int step>
__m128 table_lookup4(const float* t, __m128 lambda) {
  const auto [inside, i, a] = table_position4<n, step>(lambda);
  const __m128 t0 = _mm_i32gather_ps(t, i, 4), t1 = _mm_i32gather_ps(t + 1, i, 4);
  const __m128 v = _mm_add_ps(_mm_mul_ps(_mm_sub_ps(_mm_set1_ps(1.f), a), t0), _mm_mul_ps(a, t1));
  return _mm_and_ps(inside, v);
}

// The three CMFs interleaved, one row {x̄, ȳ, z̄, 0} per nanometre: to_xyz reads a wavelength's two
// rows with two 16-byte loads, where three separate tables took six gathers.
struct alignas(16) CieRow {
  float x, y, z, pad;
};
const std::array<CieRow, kCieSamples> kCieRows = [] {
  std::array<CieRow, kCieSamples> rows{};
  for (int i = 0; i < kCieSamples; ++i) rows[i] = {kCieX[i], kCieY[i], kCieZ[i], 0.f};
  return rows;
}();

// ∫ g(λ) ȳ(λ) dλ by the trapezoid rule on the 1 nm nodes of the CMF table.
template <class G>
double integrate_y(G&& g) {
  double s = 0;
  for (int i = 0; i < kCieSamples; ++i) s += g(360.0 + i) * kCieY[i] * ((i == 0 || i == kCieSamples - 1) ? 0.5 : 1.0);
  return s;
}

class ConstantSpectrum final : public SpectrumAt<ConstantSpectrum> {
 public:
  explicit ConstantSpectrum(float c) : c_(c) {}
  float value(float) const override { return c_; }
  float max_value() const override { return c_; }
 private:
  float c_;
};

class SigmoidSpectrum final : public Spectrum {
 public:
  SigmoidSpectrum(SigmoidPolynomial p, float scale) : p_(p), scale_(scale) {}
  float value(float l) const override { return scale_ * p_(l); }
  // Every diffuse bounce evaluates one of these: the four wavelengths in one SSE pass (the
  // compiler will not vectorise the scalar form, whose clamp it turns into branches).
  SampledSpectrum sample(const SampledWavelengths& w) const override {
    static_assert(kNumWavelengths == 4);
    // The quadratic in double, as SigmoidPolynomial::operator() (AVX: four doubles), the rest in float.
    __m256d t = _mm256_mul_pd(_mm256_sub_pd(_mm256_cvtps_pd(_mm_loadu_ps(w.lambda.data())), _mm256_set1_pd(360.0)),
                              _mm256_set1_pd(1.0 / 470.0));
    __m256d xd = _mm256_add_pd(
        _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(p_.c0), t), _mm256_set1_pd(p_.c1)), t),
        _mm256_set1_pd(p_.c2));
    xd = _mm256_min_pd(_mm256_max_pd(xd, _mm256_set1_pd(-1e18)), _mm256_set1_pd(1e18));
    __m128 x = _mm256_cvtpd_ps(xd);
    __m128 r = _mm_sqrt_ps(_mm_add_ps(_mm_set1_ps(1.f), _mm_mul_ps(x, x)));
    __m128 abs_x = _mm_andnot_ps(_mm_set1_ps(-0.f), x);
    __m128 g = _mm_div_ps(_mm_set1_ps(0.5f), _mm_mul_ps(r, _mm_add_ps(r, abs_x)));
    __m128 y = _mm_blendv_ps(g, _mm_sub_ps(_mm_set1_ps(1.f), g), _mm_cmpge_ps(x, _mm_setzero_ps()));
    SampledSpectrum s;
    _mm_storeu_ps(&s[0], _mm_mul_ps(y, _mm_set1_ps(scale_)));
    return s;
  }
  float max_value() const override { return scale_ * p_.max_value(); }
 private:
  SigmoidPolynomial p_;
  float scale_;
};

class ProductSpectrum final : public Spectrum {
 public:
  ProductSpectrum(SpectrumPtr a, SpectrumPtr b) : a_(std::move(a)), b_(std::move(b)) {}
  float value(float l) const override { return a_->value(l) * b_->value(l); }
  SampledSpectrum sample(const SampledWavelengths& w) const override { return a_->sample(w) * b_->sample(w); }
  float max_value() const override { return a_->max_value() * b_->max_value(); }
 private:
  SpectrumPtr a_, b_;
};

class TabulatedSpectrum final : public Spectrum {
 public:
  TabulatedSpectrum(const float* t, float scale) : t_(t), scale_(scale) {
    max_ = scale * *std::max_element(t, t + 95);
  }
  float value(float l) const override { return scale_ * table_lookup<95, 5>(t_, l); }  // a 5 nm table (D65)
  SampledSpectrum sample(const SampledWavelengths& w) const override {
    SampledSpectrum s;
    _mm_storeu_ps(&s[0], _mm_mul_ps(_mm_set1_ps(scale_), table_lookup4<95, 5>(t_, _mm_loadu_ps(w.lambda.data()))));
    return s;
  }
  float max_value() const override { return max_; }
 private:
  const float* t_;
  float scale_, max_;
};

// Planck's law tabulated at 1 nm over 360-830 nm (emitters are evaluated at every path vertex;
// linear interpolation of the smooth curve errs by < 1e-5 relative, an exp() per lookup costs more).
class BlackbodySpectrum final : public Spectrum {
 public:
  BlackbodySpectrum(float kelvin, float scale) {
    double y = integrate_y([&](double nm) { return blackbody(nm, kelvin); });
    double norm = scale / (y / cie_y_integral());
    for (int i = 0; i < kN; ++i) table_[i] = float(norm * blackbody(360.0 + i, kelvin));
    double peak_nm = 2.8977721e6 / kelvin;  // Wien's displacement law
    max_ = float(norm * blackbody(std::clamp(peak_nm, 360.0, 830.0), kelvin));
  }
  float value(float l) const override { return table_lookup<kN, 1>(table_.data(), l); }
  SampledSpectrum sample(const SampledWavelengths& w) const override {
    SampledSpectrum s;
    _mm_storeu_ps(&s[0], table_lookup4<kN, 1>(table_.data(), _mm_loadu_ps(w.lambda.data())));
    return s;
  }
  float max_value() const override { return max_; }
 private:
  static constexpr int kN = 471;
  std::array<float, kN> table_;
  float max_;
};

class PiecewiseLinearSpectrum final : public SpectrumAt<PiecewiseLinearSpectrum> {
 public:
  PiecewiseLinearSpectrum(std::vector<float> nm, std::vector<float> v) : nm_(std::move(nm)), v_(std::move(v)) {
    max_ = *std::max_element(v_.begin(), v_.end());
  }
  float value(float l) const override {
    if (l < nm_.front() || l > nm_.back()) return 0;
    size_t i = std::upper_bound(nm_.begin(), nm_.end(), l) - nm_.begin();
    if (i == 0) return v_.front();
    if (i >= nm_.size()) return v_.back();
    float t = (l - nm_[i - 1]) / (nm_[i] - nm_[i - 1]);
    return (1 - t) * v_[i - 1] + t * v_[i];
  }
  float max_value() const override { return max_; }
 private:
  std::vector<float> nm_, v_;
  float max_;
};

}  // namespace

double cie_y_integral() {
  // The trapezoid rule on the 1 nm nodes: exact for the piecewise-linear ȳ that cie_y evaluates.
  static const double v = integrate_y([](double) { return 1.0; });
  return v;
}

float cie_x(float l) { return table_lookup<kCieSamples, 1>(kCieX, l); }
float cie_y(float l) { return table_lookup<kCieSamples, 1>(kCieY, l); }
float cie_z(float l) { return table_lookup<kCieSamples, 1>(kCieZ, l); }
float cie_d65(float l) { return table_lookup<95, 5>(kCieD65, l); }

double blackbody(double lambda_nm, double T) {
  const double c = 299792458.0, h = 6.62606957e-34, kb = 1.3806488e-23;
  double l = lambda_nm * 1e-9, l2 = l * l;
  return (2 * h * c * c) / (l2 * l2 * l * (std::exp((h * c) / (l * kb * T)) - 1));
}

double spectrum_to_y(const Spectrum& s) {
  return integrate_y([&](double nm) { return double(s.value(float(nm))); }) / cie_y_integral();
}

SpectrumPtr make_constant_spectrum(float c) { return std::make_shared<ConstantSpectrum>(c); }

SpectrumPtr make_rgb_albedo(Vec3 rgb, RgbUpsampling mode) {
  return std::make_shared<SigmoidSpectrum>(rgb_to_sigmoid(rgb, mode), 1.f);
}

SpectrumPtr make_rgb_unbounded(Vec3 rgb, RgbUpsampling mode) {
  float m = std::max({rgb.x, rgb.y, rgb.z});
  if (m <= 0) return make_constant_spectrum(0);
  // Scale so the largest component maps to 1/2: the sigmoid then has room above and below
  // (pbrt-v4's RGBUnboundedSpectrum).
  float scale = 2 * m;
  return std::make_shared<SigmoidSpectrum>(rgb_to_sigmoid(rgb / scale, mode), scale);
}

SpectrumPtr make_d65(float scale) {
  static const double y = [] {
    TabulatedSpectrum d(kCieD65, 1.f);
    return spectrum_to_y(d);
  }();
  return std::make_shared<TabulatedSpectrum>(kCieD65, float(scale / y));
}

SpectrumPtr make_rgb_illuminant(Vec3 rgb, RgbUpsampling mode) {
  return std::make_shared<ProductSpectrum>(make_rgb_unbounded(rgb, mode), make_d65(1.f));
}

SpectrumPtr make_blackbody(float kelvin, float scale) { return std::make_shared<BlackbodySpectrum>(kelvin, scale); }

SpectrumPtr make_piecewise_linear(std::vector<float> nm, std::vector<float> values) {
  return std::make_shared<PiecewiseLinearSpectrum>(std::move(nm), std::move(values));
}

namespace {
// The visible density's constants, from its closed-form CDF: with a = 0.0072/nm and centre 538 nm,
// ∫ sech²(a(λ − 538)) dλ = tanh(a(λ − 538)) / a, so over the range the mass is (t_hi + t_lo) / a.
struct VisibleDensity {
  static constexpr float a = 0.0072f, centre = 538.f;
  float t_lo = std::tanh(a * (centre - kLambdaMin)), t_hi = std::tanh(a * (kLambdaMax - centre));
  float norm = a / (t_hi + t_lo);  // 1 / mass
};
const VisibleDensity kVisible;

}  // namespace

float visible_wavelength_pdf(float lambda) {
  if (!(lambda >= kLambdaMin && lambda <= kLambdaMax)) return 0;
  float c = std::cosh(kVisible.a * (lambda - kVisible.centre));
  return kVisible.norm / (c * c);
}

// glibc's libmvec (libc6): four logf at once, within 4 ulp. Every camera sample draws four
// wavelengths, and four scalar logf calls cost about 3 % of a Cornell-room render.
extern "C" __m128 _ZGVbN4v_logf(__m128);

// The four wavelengths at u + i/4 (mod 1), each by the inverse of the CDF
// (tanh(a(λ − 538)) + t_lo) / (t_hi + t_lo); since tanh(a(λ − 538)) = t at the sample, its
// density sech² = 1 − t² comes without a cosh.
SampledWavelengths SampledWavelengths::sample_visible(float u) {
  static_assert(kNumWavelengths == 4);
  const __m128 one = _mm_set1_ps(1.f);
  __m128 ui = _mm_add_ps(_mm_set1_ps(u), _mm_setr_ps(0.f, 0.25f, 0.5f, 0.75f));
  ui = _mm_sub_ps(ui, _mm_and_ps(_mm_cmpge_ps(ui, one), one));
  const __m128 t = _mm_sub_ps(_mm_mul_ps(ui, _mm_set1_ps(kVisible.t_hi + kVisible.t_lo)), _mm_set1_ps(kVisible.t_lo));
  const __m128 pdf = _mm_mul_ps(_mm_set1_ps(kVisible.norm), _mm_sub_ps(one, _mm_mul_ps(t, t)));
  // atanh t = ½ log((1 + t) / (1 − t))
  const __m128 log_ratio = _ZGVbN4v_logf(_mm_div_ps(_mm_add_ps(one, t), _mm_sub_ps(one, t)));
  __m128 lambda = _mm_add_ps(_mm_set1_ps(kVisible.centre), _mm_mul_ps(log_ratio, _mm_set1_ps(0.5f / kVisible.a)));
  lambda = _mm_min_ps(_mm_max_ps(lambda, _mm_set1_ps(kLambdaMin)), _mm_set1_ps(kLambdaMax));
  SampledWavelengths w;
  _mm_storeu_ps(w.lambda.data(), lambda);
  _mm_storeu_ps(w.pdf.data(), pdf);
  return w;
}

Vec3 to_xyz(const SampledSpectrum& L, const SampledWavelengths& w) {
  static_assert(kNumWavelengths == 4);
  // Every camera sample passes here: the four wavelengths in one SSE pass, a terminated one
  // (pdf 0) contributing nothing.
  const __m128 lambda = _mm_loadu_ps(w.lambda.data()), pdf = _mm_loadu_ps(w.pdf.data());
  const __m128 live = _mm_cmp_ps(pdf, _mm_setzero_ps(), _CMP_NEQ_UQ);
  const __m128 v = _mm_and_ps(live, _mm_div_ps(L.v, pdf));
  // Each wavelength's interpolated row {x̄, ȳ, z̄} times its value, summed in the order of a
  // horizontal sum ((0 + 2) + (1 + 3)).
  const TablePosition4 pos = table_position4<kCieSamples, 1>(lambda);
  const __m128 inside = pos.inside, a = pos.a;
  const __m128i i = pos.i;
  alignas(16) int idx[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(idx), i);
  auto term = [&](auto lane) {
    constexpr int l = decltype(lane)::value;
    const float* row = &kCieRows[idx[l]].x;
    const __m128 al = _mm_shuffle_ps(a, a, _MM_SHUFFLE(l, l, l, l));
    // The interpolation fused as GCC compiles table_lookup4's (a·t1 + (1 − a)·t0 in one FMA), and
    // the product kept out of an FMA with the sum below: under GCC to_xyz rounds as the three
    // lookups did (clang, which did not fuse them, now differs in the last bit).
    const __m128 r = _mm_fmadd_ps(al, _mm_load_ps(row + 4), _mm_mul_ps(_mm_sub_ps(_mm_set1_ps(1.f), al), _mm_load_ps(row)));
    const __m128 in = _mm_shuffle_ps(inside, inside, _MM_SHUFFLE(l, l, l, l));  // 0 outside the table
    __m128 p = _mm_mul_ps(_mm_shuffle_ps(v, v, _MM_SHUFFLE(l, l, l, l)), _mm_and_ps(in, r));
    asm("" : "+x"(p));
    return p;
  };
  const __m128 xyz = _mm_add_ps(_mm_add_ps(term(std::integral_constant<int, 0>{}), term(std::integral_constant<int, 2>{})),
                                _mm_add_ps(term(std::integral_constant<int, 1>{}), term(std::integral_constant<int, 3>{})));
  static const float norm = float(1.0 / (kNumWavelengths * cie_y_integral()));
  alignas(16) float out[4];
  _mm_store_ps(out, _mm_mul_ps(xyz, _mm_set1_ps(norm)));
  return {out[0], out[1], out[2]};
}

}  // namespace sweep
