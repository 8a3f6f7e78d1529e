// Colour: the CIE tables against their known integrals, the RGB → spectrum → RGB round trip under
// the colour space's white illuminant, the build-time coefficient table against a refit, and the
// output colour spaces' white points.
#include <catch2/catch.hpp>

#include "renderer/color.h"
#include "renderer/rgb2spec_fit.h"
#include "renderer/rgb_to_spectrum.h"
#include "renderer/spectral_tables.h"
#include "renderer/spectrum.h"

using namespace sweep;

namespace {
// XYZ of `s` under D65 by the trapezoid rule on a 1 nm grid (not the film's continuous integral,
// which the exact fit solves), normalised so the perfect reflector has Y = 1.
Vec3 reflect_d65_xyz(const Spectrum& s) {
  double X = 0, Y = 0, Z = 0, N = 0;
  for (int l = 360; l <= 830; ++l) {
    double w = (l == 360 || l == 830) ? 0.5 : 1.0, e = cie_d65(float(l)) * w, v = s.value(float(l));
    X += v * e * cie_x(float(l));
    Y += v * e * cie_y(float(l));
    Z += v * e * cie_z(float(l));
    N += e * cie_y(float(l));
  }
  return {float(X / N), float(Y / N), float(Z / N)};
}
}  // namespace

TEST_CASE("CIE 1931 tables integrate to their known sums", "[color]") {
  // The CIE 1931 2° functions at 1 nm (CIE 15:2004) sum to 106.8655, 106.8569 and 106.8923; the
  // build's table is the 5 nm table Sprague-interpolated (renderer/sprague.h), which gives the same
  // to 1.1e-6 (ȳ) or less. A misread or shifted table is off by 1e-4 or more (linear interpolation
  // keeps the sums to 3e-7: test_sprague.cpp checks the interpolation itself).
  double sx = 0, sy = 0, sz = 0, ty = 0;
  for (int i = 0; i < kCieSamples; ++i) {
    sx += kCieX[i];
    sy += kCieY[i];
    sz += kCieZ[i];
    ty += kCieY[i] * ((i == 0 || i == kCieSamples - 1) ? 0.5 : 1.0);
  }
  CHECK(sy == Approx(106.8569).epsilon(1e-5));
  CHECK(sx == Approx(106.8655).epsilon(1e-5));
  CHECK(sz == Approx(106.8923).epsilon(1e-5));
  CHECK(cie_y_integral() == Approx(ty).epsilon(1e-12));
  // D65's chromaticity (0.31272, 0.32903) to 3e-4.
  auto d65 = make_d65(1);
  double X = 0, Y = 0, Z = 0;
  for (int i = 0; i < kCieSamples; ++i) {
    float l = 360.f + i;
    X += d65->value(l) * kCieX[i];
    Y += d65->value(l) * kCieY[i];
    Z += d65->value(l) * kCieZ[i];
  }
  CHECK(X / (X + Y + Z) == Approx(0.31272).margin(3e-4));
  CHECK(Y / (X + Y + Z) == Approx(0.32903).margin(3e-4));
  CHECK(spectrum_to_y(*d65) == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("RGB albedo round trip: upsampled, lit by D65, back to the same linear sRGB", "[color]") {
  // Tolerance 5e-4 per component (was 0.01 with the table alone, whose trilinear interpolation
  // erred by up to ~0.005): the exact fit (renderer/rgb2spec_refine.h) solves the film's own
  // continuous integral to ~1e-5; this independent 1 nm trapezoid rule differs from that integral
  // by < 1e-4, and white (1, 1, 1), the constant 1, comes back as the film's D65 white, which is
  // 2.0e-5 low in blue against the sRGB matrix's white (2.2e-4 with the 5 nm CMFs interpolated
  // linearly; measured worst here 2.0e-5; test_rgb2spec_exact.cpp has the 1e-4 checks).
  const Vec3 cases[] = {{0.73f, 0.73f, 0.73f}, {0.63f, 0.065f, 0.05f}, {0.14f, 0.45f, 0.091f}, {0.1f, 0.2f, 0.7f},
                        {0.9f, 0.5f, 0.1f},    {0.02f, 0.02f, 0.3f},   {0.5f, 0.9f, 0.8f},    {0.33f, 0.12f, 0.61f},
                        {1.f, 1.f, 1.f},       {0.f, 0.f, 0.f},        {0.8f, 0.05f, 0.6f}};
  double worst = 0;
  for (Vec3 rgb : cases) {
    auto s = make_rgb_albedo(rgb);
    Vec3 back = xyz_to_rgb(ColorSpace::LinearSrgb, reflect_d65_xyz(*s));
    for (int k = 0; k < 3; ++k) {
      INFO("rgb " << rgb.x << "," << rgb.y << "," << rgb.z << " -> " << back.x << "," << back.y << "," << back.z);
      CHECK(std::abs(back[k] - rgb[k]) < 5e-4);
      worst = std::max(worst, double(std::abs(back[k] - rgb[k])));
    }
    // A reflectance spectrum stays within [0, 1].
    CHECK(s->max_value() <= 1.0f + 1e-6f);
  }
  WARN("worst round-trip error " << worst);
  // Grey is all but constant: the film's D65 white (the CIE tables integrated) is 2.0e-5 low in
  // blue and 0.5e-5 high in red against the sRGB matrix's white, so the spectrum that renders
  // exactly as (v, v, v) tilts by ~5e-5 across the range (a few 1e-4 with the 5 nm CMFs); a
  // non-grey fit tilts by percents.
  auto g = make_rgb_albedo({0.3f, 0.3f, 0.3f});
  for (float l : {360.f, 400.f, 550.f, 700.f, 830.f}) CHECK(g->value(l) == Approx(0.3f).epsilon(1e-3));
}

TEST_CASE("the build-time RGB-to-spectrum table matches a refit of one of its columns", "[color]") {
  // The generator's inputs: the 1 nm CMFs and D65 linearly interpolated to 1 nm.
  ColorMatching cm;
  for (int i = 0; i < kCieSamples; ++i) {
    cm.x.push_back(kCieX[i]);
    cm.y.push_back(kCieY[i]);
    cm.z.push_back(kCieZ[i]);
    cm.illuminant.push_back(cie_d65(360.f + i));
  }
  const int res = kRgb2SpecRes;
  std::vector<float> mine(size_t(3) * res * res * res * 3, 0.f);
  // Two columns in different max-channel slices. The fit is deterministic, but where the CIELAB
  // residual is flat (near black, where many coefficient triples give the same colour) rounding
  // differences between the generator's and this build can move the coefficients a little; what
  // must agree is the spectrum they define: to 1e-4 in reflectance at every wavelength.
  for (auto [l, xi, yi] : {std::tuple{0, 7, 20}, std::tuple{2, res - 1, 3}}) {
    fit_rgb2spec_column(cm, res, l, xi, yi, mine.data());
    for (int zi = 0; zi < res; ++zi) {
      size_t i = (((size_t(l) * res + zi) * res + yi) * res + xi) * 3;
      SigmoidPolynomial a{mine[i], mine[i + 1], mine[i + 2]}, b{kRgb2SpecData[i], kRgb2SpecData[i + 1], kRgb2SpecData[i + 2]};
      double worst = 0;
      for (int lam = 360; lam <= 830; lam += 5) worst = std::max(worst, double(std::abs(a(float(lam)) - b(float(lam)))));
      INFO("column l=" << l << " x=" << xi << " y=" << yi << " z=" << zi);
      // The black node (z = 0) is approached only asymptotically (the sigmoid never reaches 0), so
      // both fits stop at some reflectance below 1e-3 there.
      CHECK(worst < (zi == 0 ? 1e-3 : 1e-4));
    }
    // And each refitted node reproduces its RGB to ΔE-level accuracy.
    for (int zi : {res / 2, res - 1}) {
      auto rgb = rgb2spec_cell_rgb(l, xi, yi, zi, res);
      size_t i = (((size_t(l) * res + zi) * res + yi) * res + xi) * 3;
      auto back = reflectance_to_srgb(cm, {mine[i], mine[i + 1], mine[i + 2]});
      for (int k = 0; k < 3; ++k) CHECK(back[k] == Approx(rgb[k]).margin(2e-3));
    }
  }
}

TEST_CASE("output colour spaces map the D65 white to (1, 1, 1)", "[color]") {
  Vec3 white{0.95047f, 1.f, 1.08883f};
  for (ColorSpace cs : {ColorSpace::LinearSrgb, ColorSpace::AcesCg}) {
    Vec3 rgb = xyz_to_rgb(cs, white);
    // ACEScg's white is D60: Bradford adaptation maps D65 onto it, so white stays (1,1,1) to 1e-3.
    CHECK(rgb.x == Approx(1).margin(2e-3));
    CHECK(rgb.y == Approx(1).margin(2e-3));
    CHECK(rgb.z == Approx(1).margin(2e-3));
  }
  // sRGB red primary in ACEScg (a published value: 0.6131, 0.0702, 0.0206).
  Vec3 red = xyz_to_rgb(ColorSpace::AcesCg, srgb_to_xyz({1, 0, 0}));
  CHECK(red.x == Approx(0.6131).margin(2e-3));
  CHECK(red.y == Approx(0.0702).margin(2e-3));
  CHECK(red.z == Approx(0.0206).margin(2e-3));
}

TEST_CASE("blackbody emitters are normalised to their luminance and follow Planck's law", "[color]") {
  for (float K : {2700.f, 5000.f, 6500.f}) {
    auto b = make_blackbody(K, 3.f);
    CHECK(spectrum_to_y(*b) == Approx(3.0).epsilon(1e-4));
    // The tabulated curve against Planck's law at wavelengths between table nodes (ratio to 500 nm).
    for (double l : {402.5, 555.3, 701.7}) {
      double expected = blackbody(l, K) / blackbody(500.0, K);
      CHECK(b->value(float(l)) / b->value(500.f) == Approx(expected).epsilon(1e-4));
    }
  }
}

TEST_CASE("a spectrum's four-wavelength evaluation equals its value at each wavelength", "[color]") {
  // sample() has its own vectorised or devirtualised code per spectrum class: it must be the
  // same function as value(). Tolerance 1e-6 relative: only fused multiply-adds may differ.
  std::vector<SpectrumPtr> spectra = {make_constant_spectrum(0.3f),
                                      make_rgb_albedo({0.8f, 0.2f, 0.1f}),
                                      make_rgb_albedo({0.f, 0.f, 1.f}),  // saturated: large sigmoid argument
                                      make_rgb_albedo({1.f, 1.f, 1.f}),
                                      make_rgb_unbounded({3.f, 1.f, 0.5f}),
                                      make_rgb_illuminant({1.f, 0.5f, 0.25f}),
                                      make_blackbody(3000.f, 2.f),
                                      make_d65(),
                                      make_piecewise_linear({400.f, 500.f, 700.f}, {0.f, 1.f, 0.5f})};
  for (size_t k = 0; k < spectra.size(); ++k)
    for (float u : {0.f, 0.1f, 0.37f, 0.5f, 0.93f, 0.999f}) {
      SampledWavelengths w = SampledWavelengths::sample_uniform(u);
      SampledSpectrum s = spectra[k]->sample(w);
      for (int i = 0; i < kNumWavelengths; ++i) {
        float v = spectra[k]->value(w.lambda[i]);
        INFO("spectrum " << k << " at " << w.lambda[i] << " nm");
        CHECK(std::abs(s[i] - v) <= 1e-6f * std::max(1.f, std::abs(v)));
      }
    }
  // The tables' edges and beyond (the vectorised lookups clamp their gathers into the table and
  // must still give 0 outside it), and a NaN wavelength, which is outside too.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (auto lambdas : {std::array<float, 4>{359.5f, 360.f, 830.f, 830.5f}, std::array<float, 4>{nan, 1000.f, -5.f, 829.99f},
                       std::array<float, 4>{360.001f, 364.9f, 365.f, 825.2f}})
    for (size_t k = 0; k < spectra.size(); ++k) {
      SampledWavelengths w;
      w.lambda = lambdas;
      w.pdf.fill(1.f);
      SampledSpectrum s = spectra[k]->sample(w);
      for (int i = 0; i < kNumWavelengths; ++i) {
        float v = spectra[k]->value(w.lambda[i]);
        INFO("spectrum " << k << " at " << w.lambda[i] << " nm");
        if (std::isnan(v)) continue;  // a sigmoid's own value at NaN: not a table's
        CHECK(std::abs(s[i] - v) <= 1e-6f * std::max(1.f, std::abs(v)));
      }
    }
}

TEST_CASE("to_xyz is the pdf-weighted sum of the matching functions over the live wavelengths", "[color]") {
  // The reference is the plain scalar sum; to_xyz itself is vectorised. A terminated wavelength
  // (pdf 0) contributes nothing, whatever its value. 1e-6 relative: summation order only.
  const double norm = 1.0 / (kNumWavelengths * cie_y_integral());
  for (float u : {0.f, 0.21f, 0.5f, 0.77f, 0.999f}) {
    SampledWavelengths w = SampledWavelengths::sample_visible(u);
    SampledSpectrum L;
    for (int i = 0; i < kNumWavelengths; ++i) L[i] = 0.3f + 0.5f * float(i);
    for (bool terminated : {false, true}) {
      if (terminated) w.terminate_secondary();
      double X = 0, Y = 0, Z = 0;
      for (int i = 0; i < kNumWavelengths; ++i) {
        if (w.pdf[i] == 0) continue;
        X += L[i] / w.pdf[i] * cie_x(w.lambda[i]);
        Y += L[i] / w.pdf[i] * cie_y(w.lambda[i]);
        Z += L[i] / w.pdf[i] * cie_z(w.lambda[i]);
      }
      Vec3 xyz = to_xyz(L, w);
      INFO("u " << u << (terminated ? ", secondaries terminated" : ""));
      CHECK(xyz.x == Approx(X * norm).epsilon(1e-6));
      CHECK(xyz.y == Approx(Y * norm).epsilon(1e-6));
      CHECK(xyz.z == Approx(Z * norm).epsilon(1e-6));
    }
  }
}
