// Chi-square tests of the warps (cosine hemisphere, sphere, cone, disc, triangle), of the
// piecewise-constant distributions and the visible-wavelength density, and of the chi-square
// helper itself on a wrong density.
#include <catch2/catch.hpp>

#include "renderer/sampler.h"
#include "renderer/sampling.h"
#include "renderer/spectrum.h"
#include "tests/support/chi2.h"

using namespace sweep;
using namespace sweep::test;

namespace {
// 1% significance over the ~10 sampling tests in this file: a correct sampler fails 1 run in 1000.
constexpr double kAlpha = 0.01 / 10;
constexpr size_t kN = 200000;
}  // namespace

TEST_CASE("chi2 helper: survival function matches known values", "[chi2]") {
  // chi2 survival for dof 2 is exp(-x/2); for dof 1 at x = 3.841 it is 0.05.
  CHECK(chi2_survival(4.0, 2) == Approx(std::exp(-2.0)).epsilon(1e-9));
  CHECK(chi2_survival(3.841459, 1) == Approx(0.05).epsilon(1e-4));
  CHECK(chi2_survival(124.342, 100) == Approx(0.05).epsilon(1e-3));
}

TEST_CASE("chi2 helper rejects a sampler whose density is wrong", "[chi2]") {
  // Uniform disc sampling claimed as cosine-hemisphere projection (r = sqrt(u) vs r = u) must fail.
  Pcg32 rng(1);
  Chi2Domain d{-1, 1, 0, 2 * kPi, 20, 20};
  auto r = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
    float rr = rng.next_float(), phi = 2 * kPi * rng.next_float();  // wrong: r uniform, not sqrt
    float ct = std::sqrt(1 - rr * rr);
    return Vec2{ct, phi};
  }, integrate_pdf([](double ct, double) { return ct > 0 ? ct / kPiD : 0.0; }));
  INFO(r.summary());
  CHECK(r.p_value < 1e-10);
}

TEST_CASE("cosine hemisphere sampling matches cos(theta)/pi", "[chi2][sampling]") {
  Pcg32 rng(2);
  Chi2Domain d{-1, 1, 0, 2 * kPi, 20, 40};
  auto r = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
    Vec3 w = sample_cosine_hemisphere({rng.next_float(), rng.next_float()});
    return direction_to_chi2(w);
  }, integrate_pdf([](double ct, double) { return cosine_hemisphere_pdf(float(ct)); }));
  INFO(r.summary());
  CHECK(r.p_value > kAlpha);
}

TEST_CASE("uniform sphere and cone sampling match their densities", "[chi2][sampling]") {
  Pcg32 rng(3);
  Chi2Domain d{-1, 1, 0, 2 * kPi, 20, 40};
  auto rs = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
    return direction_to_chi2(sample_uniform_sphere({rng.next_float(), rng.next_float()}));
  }, integrate_pdf([](double, double) { return 1 / (4 * kPiD); }));
  INFO(rs.summary());
  CHECK(rs.p_value > kAlpha);
  const float cos_max = 0.7f;
  auto rc = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
    return direction_to_chi2(sample_uniform_cone({rng.next_float(), rng.next_float()}, cos_max));
  }, integrate_pdf([&](double ct, double) { return ct >= cos_max ? 1 / (2 * kPiD * (1 - cos_max)) : 0.0; }, 16));
  INFO(rc.summary());
  CHECK(rc.p_value > kAlpha);
}

TEST_CASE("concentric disc and triangle sampling are uniform", "[chi2][sampling]") {
  Pcg32 rng(4);
  Chi2Domain d{-1, 1, -1, 1, 24, 24};
  auto rd = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
    return sample_disk_concentric({rng.next_float(), rng.next_float()});
  }, integrate_pdf([](double x, double y) { return x * x + y * y <= 1 ? 1 / kPiD : 0.0; }, 16));
  INFO(rd.summary());
  CHECK(rd.p_value > kAlpha);
  Chi2Domain t{0, 1, 0, 1, 20, 20};
  auto rt = chi2_test(t, kN, [&]() -> std::optional<Vec2> {
    return sample_uniform_triangle({rng.next_float(), rng.next_float()});
  }, integrate_pdf([](double b0, double b1) { return b0 + b1 <= 1 ? 2.0 : 0.0; }, 16));
  INFO(rt.summary());
  CHECK(rt.p_value > kAlpha);
}

TEST_CASE("Distribution2D samples proportional to its table and reports that pdf", "[chi2][sampling]") {
  const int nu = 7, nv = 5;
  std::vector<float> f(nu * nv);
  for (int i = 0; i < nu * nv; ++i) f[i] = float((i * 37) % 11 + (i % 3 == 0 ? 0 : 1));
  Distribution2D dist(f, nu, nv);
  Pcg32 rng(5);
  Chi2Domain d{0, 1, 0, 1, nu, nv};
  double total = 0;
  for (float v : f) total += v;
  auto r = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
    float pdf;
    Vec2 p = dist.sample({rng.next_float(), rng.next_float()}, &pdf);
    CHECK(pdf == Approx(dist.pdf(p)).epsilon(1e-4));
    return p;
  }, [&](double x0, double, double y0, double) {
    int i = int(std::lround(x0 * nu)), j = int(std::lround(y0 * nv));
    return f[j * nu + i] / total;
  });
  INFO(r.summary());
  CHECK(r.p_value > kAlpha);
}

TEST_CASE("tent filter sampling matches its density", "[chi2][sampling]") {
  Pcg32 rng(6);
  const float rad = 1.5f;
  Chi2Domain d{-rad, rad, -rad, rad, 30, 30};
  auto rt = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
    return Vec2{sample_tent(rng.next_float(), rad), sample_tent(rng.next_float(), rad)};
  }, integrate_pdf([&](double x, double y) {
    return std::max(0.0, 1 - std::abs(x) / rad) / rad * std::max(0.0, 1 - std::abs(y) / rad) / rad;
  }));
  INFO(rt.summary());
  CHECK(rt.p_value > kAlpha);
}

TEST_CASE("visible wavelengths: samples follow the density they report, which integrates to 1", "[chi2][sampling]") {
  // The density by the midpoint rule on 0.01 nm steps: its own error is ~1e-9, so 1e-5 only
  // allows float rounding; a wrong normalisation constant is off by far more.
  double mass = 0;
  for (double l = kLambdaMin + 0.005; l < kLambdaMax; l += 0.01) mass += visible_wavelength_pdf(float(l)) * 0.01;
  CHECK(mass == Approx(1.0).epsilon(1e-5));
  CHECK(visible_wavelength_pdf(kLambdaMin - 1) == 0);
  CHECK(visible_wavelength_pdf(kLambdaMax + 1) == 0);
  // Every one of the four stratified wavelengths, drawn from a uniform u, has that density: a
  // chi-square over 47 bins of 10 nm (the y axis is a dummy single bin).
  Pcg32 rng(11);
  Chi2Domain d{kLambdaMin, kLambdaMax, 0, 1, 47, 1};
  for (int i = 0; i < kNumWavelengths; ++i) {
    bool pdf_ok = true;
    auto r = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
      SampledWavelengths w = SampledWavelengths::sample_visible(rng.next_float());
      pdf_ok &= std::abs(w.pdf[i] - visible_wavelength_pdf(w.lambda[i])) <= 1e-7f;
      return Vec2{w.lambda[i], 0.5f};
    }, integrate_pdf([](double l, double) { return visible_wavelength_pdf(float(l)); }, 16));
    INFO("wavelength " << i << ": " << r.summary());
    CHECK(r.p_value > kAlpha);
    CHECK(pdf_ok);
  }
}
