// Sub-pixel registration by phase correlation against shifts we made ourselves.
#include <catch2/catch.hpp>

#include <cmath>

#include "post/boundary.h"
#include "post/convolve.h"
#include "post/metrics.h"
#include "post/noise.h"
#include "post/registration.h"
#include "post_test_support.h"
#include "renderer/image_io.h"

using namespace sweep;
using namespace sweep::post;

namespace {
Plane noisy(const Plane& p, double sigma, uint64_t seed) {
  Image img(p.width, p.height, {"Y"});
  img.data = p.px;
  add_noise(img, NoiseParams{sigma, std::nullopt, seed});
  return Plane(p.width, p.height, img.data);
}
Plane binomial_3x3() {
  Plane k(3, 3);
  const float w[3] = {0.25f, 0.5f, 0.25f};
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) k.at(x, y) = w[x] * w[y];
  return k;
}
}  // namespace

TEST_CASE("apply_shift by a whole pixel is an exact circular shift", "[post][registration]") {
  Plane p = test::natural_like_image(32, 24, 5);
  Plane q = apply_shift(p, Shift{3, -2});
  double err = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) err = std::max(err, double(std::abs(q.at(x, y) - p.at((x - 3 + 32) % 32, (y + 2) % 24))));
  CHECK(err < 1e-5);  // two float FFTs of [0,1] data
}

TEST_CASE("phase correlation recovers a known sub-pixel shift within 0.05 px", "[post][registration]") {
  // 0.05 px is the brief's requirement; the refinement grid is 1/4000 px, so what remains is the
  // data's own error (noise, and for the cropped case the non-periodic window edges).
  Plane ref = test::natural_like_image(128, 128, 6);
  for (Shift truth : {Shift{3.37, -1.62}, Shift{-0.25, 0.5}, Shift{10.8, 7.05}}) {
    {  // circular shift with noise
      Plane moved = noisy(apply_shift(ref, truth), 0.01, 11);
      Shift s = estimate_shift({moved}, {ref});
      INFO("truth " << truth.dx << ", " << truth.dy << "; found " << s.dx << ", " << s.dy);
      CHECK(std::abs(s.dx - truth.dx) < 0.05);
      CHECK(std::abs(s.dy - truth.dy) < 0.05);
    }
    {  // two windows cut from a larger shifted image (not periodic)
      Plane big = test::natural_like_image(192, 192, 7);
      Plane big_moved = apply_shift(big, truth);
      Frame window{32, 32, 128, 128};
      Plane a = noisy(crop(big_moved, window), 0.01, 12), b = crop(big, window);
      Shift s = estimate_shift({a}, {b});
      INFO("truth " << truth.dx << ", " << truth.dy << "; found " << s.dx << ", " << s.dy);
      CHECK(std::abs(s.dx - truth.dx) < 0.05);
      CHECK(std::abs(s.dy - truth.dy) < 0.05);
    }
  }
}

TEST_CASE("registering then shifting back restores the reference", "[post][registration]") {
  // A sub-pixel shift cannot be undone at the Nyquist frequency (that component is only scaled by
  // cos(pi s)), so the reference is first blurred by [1 2 1]/4 in x and y, whose OTF is 0 there.
  Plane ref = convolve_plane(test::natural_like_image(64, 64, 8), binomial_3x3(), Boundary::Periodic);
  const Shift truth{-2.3, 4.6};
  Plane moved = apply_shift(ref, truth);
  // Undoing the true shift is exact up to float FFT rounding (~1e-7 per pixel, MSE ~1e-14).
  CHECK(mean_squared_error(apply_shift(moved, Shift{-truth.dx, -truth.dy}), ref) < 1e-12);
  // Undoing the estimated one leaves MSE ~ e^2 mean|grad|^2; the apodisation window biases the
  // estimate of an exact circular shift by up to ~0.003 px, and mean|grad|^2 < 1 here, so < 1e-5.
  Shift s = estimate_shift({moved}, {ref});
  CHECK(mean_squared_error(apply_shift(moved, Shift{-s.dx, -s.dy}), ref) < 1e-5);
}
