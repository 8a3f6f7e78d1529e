// The exact RGB-to-spectrum fit over a dense sample of the gamut: the measurement behind the table
// in scenes/README.md (RGB upsampling), with the bounds it states. Heavy (~1 min: 342 000 fits and
// as many 1410-point integrals of the renderer's own float evaluation); the default suite runs
// the same checks on a 25³ grid (test_rgb2spec_exact.cpp).
#include <catch2/catch.hpp>

#include <random>

#include "renderer/rgb2spec_refine.h"
#include "renderer/rgb_to_spectrum.h"

using namespace sweep;

TEST_CASE("RGB round trip over a 64-cube grid and 80 000 random values by class", "[color][heavy]") {
  std::vector<Vec3> pts;
  const int n = 64;
  for (int r = 0; r < n; ++r)
    for (int g = 0; g < n; ++g)
      for (int b = 0; b < n; ++b) pts.push_back({float(r) / (n - 1), float(g) / (n - 1), float(b) / (n - 1)});
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  // Reflectances: a quarter with one channel scaled by 1e-2 and a quarter by 1e-4.
  for (int i = 0; i < 40000; ++i) {
    Vec3 v{u(rng), u(rng), u(rng)};
    if (i % 4 == 1) v[i % 3] *= 1e-2f;
    if (i % 4 == 2) v[i % 3] *= 1e-4f;
    pts.push_back(v);
  }
  const size_t n_reflectance = pts.size();
  // Emitters: the value make_rgb_illuminant fits, rgb / (2·max).
  for (int i = 0; i < 40000; ++i) {
    Vec3 v{u(rng), u(rng), u(rng)};
    if (i % 4 == 1) v[i % 3] *= 1e-2f;
    float m = std::max({v.x, v.y, v.z});
    if (m > 0) pts.push_back(v / (2 * m));
  }
  // Classes by the smallest channel over the largest: ≥ 1e-2, ≥ 1e-3, ≥ 1e-4 (relative error per
  // channel), below (absolute error over the largest channel); and the boundary (a channel 0 or 1).
  double rel[2][3] = {}, tiny[2] = {}, boundary = 0, white = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    Vec3 p = pts[i];
    float mx = std::max({p.x, p.y, p.z}), mn = std::min({p.x, p.y, p.z});
    if (mx <= 0) continue;
    auto back = film_srgb_of_polynomial(rgb_to_sigmoid(p), 1);
    int e = i >= n_reflectance;
    for (int k = 0; k < 3; ++k) {
      double abs_err = std::abs(back[k] - p[k]);
      if (p.x == 1 && p.y == 1 && p.z == 1) white = std::max(white, abs_err);
      else if (mn <= 0 || mx >= 1) boundary = std::max(boundary, abs_err);
      else if (mn < 1e-4f * mx) tiny[e] = std::max(tiny[e], abs_err / mx);
      else {
        int c = mn >= 1e-2f * mx ? 0 : (mn >= 1e-3f * mx ? 1 : 2);
        rel[e][c] = std::max(rel[e][c], abs_err / p[k]);
      }
    }
  }
  for (int e = 0; e < 2; ++e) {
    WARN((e ? "emitters" : "reflectances") << ": relative error " << rel[e][0] << " (smallest/largest >= 1e-2), "
                                          << rel[e][1] << " (>= 1e-3), " << rel[e][2] << " (>= 1e-4); below: "
                                          << tiny[e] << " of the largest channel");
    // The 1e-4 wherever every channel is at least 1e-3 of the largest (measured ≤ 1.3e-5).
    CHECK(rel[e][0] < 1e-4);
    CHECK(rel[e][1] < 1e-4);
    // Between 1e-4 and 1e-3 of the largest, float's floor for a difference of that size shows
    // (measured 1.2e-4); below, an absolute 1e-6 of the largest channel (measured ~4e-8).
    CHECK(rel[e][2] < 1e-3);
    CHECK(tiny[e] < 1e-6);
  }
  WARN("boundary: absolute error " << boundary << " (a channel at 0 or 1), white (1,1,1) " << white);
  CHECK(boundary < 1e-6);
  // White is the constant 1, which the film renders as its D65 white: 2.0e-5 low in blue (measured
  // 1.95e-5; it was 2.2e-4 with the 5 nm CMFs interpolated linearly, and the bound 3e-4).
  CHECK(white < 3e-5);
}
