// The exact RGB-to-spectrum fit (renderer/rgb2spec_refine.h): RGB → sigmoid spectrum → RGB through
// the film's own conversion (wavelengths sampled from the visible density, to_xyz, the sRGB
// matrix) and by dense quadrature, against the 1e-4-per-channel target of issue #16, with the
// build-time table alone shown to miss it (so these tests fail with the table lookup).
#include <catch2/catch.hpp>

#include <random>

#include "renderer/color.h"
#include "renderer/rgb2spec_refine.h"
#include "renderer/rgb_to_spectrum.h"
#include "renderer/spectrum.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

// The film's estimate of a spectrum's linear sRGB, with the renderer's own wavelength sampling
// (sample_visible) and XYZ projection (to_xyz), the hero u on n evenly spaced points: a
// stratified quadrature of the same integral the film's Monte Carlo estimate converges to, with
// error O(1/n²) (≪ 1e-6 at n = 2¹⁶) instead of noise.
// `lit`: a reflectance, seen under make_d65(1) (the colour space's illuminant, luminance 1).
std::array<double, 3> through_film(const Spectrum& s, bool lit = false, int n = 1 << 16) {
  double xyz[3] = {0, 0, 0};
  auto d65 = make_d65(1);
  for (int i = 0; i < n; ++i) {
    SampledWavelengths w = SampledWavelengths::sample_visible((i + 0.5f) / n);
    SampledSpectrum L = s.sample(w);
    if (lit) L *= d65->sample(w);
    Vec3 v = to_xyz(L, w);
    for (int k = 0; k < 3; ++k) xyz[k] += v[k];
  }
  Vec3 rgb = xyz_to_rgb(ColorSpace::LinearSrgb, Vec3{float(xyz[0] / n), float(xyz[1] / n), float(xyz[2] / n)});
  return {rgb.x, rgb.y, rgb.z};
}

double max_rel(const std::array<double, 3>& got, Vec3 want) {
  double e = 0;
  for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(got[k] / want[k] - 1));
  return e;
}

// A scene's worth of spectra: the value an emitter RGB `rgb` becomes, as scene loading builds it.
std::array<double, 3> emitter_through_film(Vec3 rgb) { return through_film(*make_rgb_illuminant(rgb)); }

}  // namespace

TEST_CASE("film quadrature: the fit's integral equals a 36-point-per-nm rule on the float evaluation", "[color]") {
  // The fit integrates in double with 2 Gauss-Legendre points per nm; the renderer evaluates the
  // polynomial in float at float wavelengths (here: 12 intervals of 3 points per nm). Both must give the same RGB to 2e-6 relative (float
  // rounding of S is ~1e-7), for gentle and for the steepest fitted spectra (a saturated colour's
  // coefficients run to the hundreds).
  for (Vec3 rgb : {Vec3{0.5f, 0.35f, 0.12f}, Vec3{0.63f, 0.065f, 0.05f}, Vec3{0.02f, 0.02f, 0.9f},
                   Vec3{0.9f, 0.9f, 0.01f}, Vec3{0.3f, 0.3f, 0.3f}, Vec3{0.00105f, 0.73f, 0.0755f}}) {
    SigmoidPolynomial p = rgb_to_sigmoid(rgb);
    auto a = film_srgb_of_sigmoid({p.c0, p.c1, p.c2});
    auto b = film_srgb_of_polynomial(p, 12);
    INFO("rgb " << rgb.x << "," << rgb.y << "," << rgb.z << " coefficients " << p.c0 << " " << p.c1 << " " << p.c2);
    // Plus 1e-8 of the largest channel: a channel 1e-3 of the others is their difference and
    // inherits their float rounding.
    double mx = std::max({b[0], b[1], b[2]});
    for (int k = 0; k < 3; ++k) CHECK(std::abs(a[k] - b[k]) < 2e-6 * b[k] + 1e-8 * mx);
  }
}

TEST_CASE("the RGB light (17, 12, 4) through the film's wavelength sampling comes back to 1e-4", "[color]") {
  // Issue #16: the 32³ table returned this light as 0.9997/0.9979/0.9940 of itself; pbrt-v4's 64³
  // table is 0.17 % low in blue. Through the film (pbrt's scaling: 2·max, table(rgb / scale), × D65).
  const Vec3 L{17, 12, 4};
  auto back = emitter_through_film(L);
  INFO("rendered as " << back[0] << ", " << back[1] << ", " << back[2]);
  CHECK(max_rel(back, L) < 1e-4);
  // The table alone, through the same path, misses by more than 1e-3: this test fails with it.
  SigmoidPolynomial table = rgb_to_sigmoid_table(L / 34.f);
  auto t = film_srgb_of_polynomial(table);
  for (double& v : t) v *= 34;
  CHECK(max_rel(t, L) > 1e-3);
}

TEST_CASE("a saturated red wall's RGB comes back to 1e-4 in every channel, its blue included", "[color]") {
  // The Cornell red (0.63, 0.065, 0.05): issue #16 measured its blue 18 % below pbrt's with the
  // table. Under D65 (the albedo seen by the film through a D65 light of luminance 1).
  const Vec3 red{0.63f, 0.065f, 0.05f};
  auto back = through_film(*make_rgb_albedo(red), true);
  INFO("came back as " << back[0] << ", " << back[1] << ", " << back[2]);
  CHECK(max_rel(back, red) < 1e-4);
  auto t = film_srgb_of_polynomial(rgb_to_sigmoid_table(red));
  CHECK(std::abs(t[2] / red.z - 1) > 1e-3);  // the table alone
}

TEST_CASE("RGB round trip over a 25-cube grid and random points: interior within 1e-4, boundary stated", "[color]") {
  // Through the renderer's float evaluation of S (film_srgb_of_polynomial). Three classes:
  // - interior: every channel in (0, 1) and at least 1e-3 of the largest. Bound 1e-4 relative per
  //   channel, the target (measured worst 9e-6 over a 64³ grid and 80 000 random values,
  //   scenes/README.md; the table alone errs by up to 200 % there).
  // - near the boundary: a channel below 1e-3 of the largest. Such a channel is a difference of
  //   terms ~1000 times larger (the sRGB matrix's negative entries), so float evaluation of S
  //   bounds its absolute error, not its relative one: bound 1e-6 of the largest channel
  //   (measured 4e-8; 1e-4 relative holds down to a channel ~4e-4 of the largest).
  // - boundary: a channel at 0 (the sigmoid is never 0) or 1 (only the constant 1 reaches it).
  //   Absolute error, bound 3e-4: white (1, 1, 1) comes back as the film's D65 white, 2.0e-5 low
  //   in blue against the sRGB matrix's white (2.2e-4 with the 5 nm CMFs); the other boundary
  //   values here are measured below 3e-5 (test_rgb2spec_dense.cpp finds up to 1.6e-4 for a
  //   channel at 1 on its denser grid).
  const int n = 24;
  double worst_interior = 0, worst_near = 0, worst_boundary = 0;
  auto check = [&](Vec3 rgb) {
    float mx = std::max({rgb.x, rgb.y, rgb.z}), mn = std::min({rgb.x, rgb.y, rgb.z});
    if (mx <= 0) return;
    auto back = film_srgb_of_polynomial(rgb_to_sigmoid(rgb), 1);
    INFO("rgb " << rgb.x << "," << rgb.y << "," << rgb.z << " -> " << back[0] << "," << back[1] << "," << back[2]);
    for (int k = 0; k < 3; ++k) {
      double abs_err = std::abs(back[k] - rgb[k]);
      if (mn <= 0 || mx >= 1) {
        worst_boundary = std::max(worst_boundary, abs_err);
        CHECK(abs_err < 3e-4);
      } else if (mn < 1e-3f * mx) {
        worst_near = std::max(worst_near, abs_err / mx);
        CHECK(abs_err < 1e-6 * mx);
      } else {
        worst_interior = std::max(worst_interior, abs_err / rgb[k]);
        CHECK(abs_err < 1e-4 * rgb[k]);
      }
    }
  };
  for (int r = 0; r <= n; ++r)
    for (int g = 0; g <= n; ++g)
      for (int b = 0; b <= n; ++b) check(Vec3{float(r) / n, float(g) / n, float(b) / n});
  std::mt19937 rng(16);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int i = 0; i < 3000; ++i) {
    // A third uniform, a third with one channel scaled by 1e-2, a third by 1e-4 (saturated colours).
    Vec3 v{u(rng), u(rng), u(rng)};
    if (i % 3 == 1) v[i % 2] *= 1e-2f;
    if (i % 3 == 2) v[2 - i % 2] *= 1e-4f;
    check(v);
  }
  WARN("worst interior relative error " << worst_interior << ", near-boundary error / largest channel " << worst_near
                                        << ", boundary absolute error " << worst_boundary);
}

TEST_CASE("emitter RGBs of any magnitude, scaled by 2 max as pbrt does, come back to 1e-4 through the film", "[color]") {
  // make_rgb_illuminant: scale = 2·max, S(rgb / scale) × D65: the fitted value has max 1/2, so it is
  // interior whenever every channel is > 0. Through the film's own wavelength sampling.
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  double worst = 0;
  for (int i = 0; i < 40; ++i) {
    float mag = std::pow(10.f, -3 + 6 * u(rng));
    Vec3 L = Vec3{0.002f + u(rng), 0.002f + u(rng), 0.002f + u(rng)} * mag;
    auto back = emitter_through_film(L);
    INFO("L " << L.x << "," << L.y << "," << L.z << " -> " << back[0] << "," << back[1] << "," << back[2]);
    CHECK(max_rel(back, L) < 1e-4);
    worst = std::max(worst, max_rel(back, L));
  }
  WARN("worst emitter round trip through the film " << worst);
  // Grey emitters are interior too: (1,1,1) is D65 scaled so that the film gives (1,1,1).
  CHECK(max_rel(emitter_through_film({1, 1, 1}), {1, 1, 1}) < 1e-4);
}

TEST_CASE("a directly seen RGB light renders as its RGB to 1e-4", "[color]") {
  // A pinhole camera looking at a quad emitter that fills the view: every pixel's expected value is
  // L = (17, 12, 4). The image mean over 16² pixels × 256 spp averages 2¹⁶ camera samples whose
  // wavelengths the Sobol sampler stratifies; its spectral noise is measured here (the spread of
  // the per-row means) and the bound is 1e-4 plus 4 standard errors of that mean.
  const Vec3 L{17, 12, 4};
  json j = {
      {"film", {{"resolution", {16, 16}}}},
      {"integrator", {{"type", "path"}, {"max_depth", 1}}},
      {"camera", {{"type", "pinhole"}, {"fov", 20}, {"look_at", {{"eye", {0, 0, 4}}, {"target", {0, 0, 0}}}}}},
      {"objects",
       {{{"name", "light"},
         {"shape", {{"type", "quad"}, {"corner", {-5, -5, 0}}, {"edge1", {10, 0, 0}}, {"edge2", {0, 10, 0}}}},
         {"material", {{"type", "diffuse"}, {"reflectance", 0}}},
         {"emission", {{"radiance", {L.x, L.y, L.z}}}}}}},
  };
  auto scene = scene_from(j);
  Image img = render_scene(*scene, 256);
  for (int c = 0; c < 3; ++c) {
    double sum = 0, rows[16] = {};
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) rows[y] += img.at(x, y, c) / img.width;
    for (double r : rows) sum += r;
    double mean = sum / img.height, var = 0;
    for (double r : rows) var += (r - mean) * (r - mean) / (img.height - 1);
    double se = std::sqrt(var / img.height);
    INFO("channel " << c << ": mean " << mean << ", standard error " << se);
    CHECK(se < 1e-4 * L[c]);  // the bound below must stay meaningful (measured ≤ 2.2e-5 · L)
    CHECK(std::abs(mean / L[c] - 1) < 1e-4 + 4 * se / L[c]);
  }
}

TEST_CASE("fitting many values gives each value's own fit, whatever the thread count", "[color]") {
  std::vector<Vec3> v;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int i = 0; i < 300; ++i) {
    Vec3 x = (i % 3 || v.empty()) ? Vec3{u(rng), u(rng), u(rng)} : v[i / 3];  // with repeats
    v.push_back(x);
  }
  v.push_back({0, 0, 0});
  auto many = rgb_to_sigmoid_many(v);
  REQUIRE(many.size() == v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    SigmoidPolynomial one = rgb_to_sigmoid(v[i]);
    INFO("value " << i);
    CHECK(many[i].c0 == one.c0);
    CHECK(many[i].c1 == one.c1);
    CHECK(many[i].c2 == one.c2);
  }
}
