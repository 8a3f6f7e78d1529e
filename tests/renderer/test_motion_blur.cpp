// Motion blur: an emissive square moving at constant velocity during a box shutter must render to
// its analytic time-averaged coverage, pixel by pixel; keyframed motion must agree with the same
// motion given as a velocity.
#include <catch2/catch.hpp>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

// Pinhole at the origin looking down -z; a unit-radiance square of side a at depth 2, moving +x by
// D over the exposure. The fov (along the shorter, 8 px axis) makes the 64 px film span x ∈ [-1, 1] at depth 2:
// pixel i covers world x ∈ [-1 + i/32, -1 + (i+1)/32].
json square_scene(const json& motion, double a = 0.5) {
  json obj = {{"name", "square"},
              {"shape", {{"type", "quad"}, {"corner", {-a / 2, -a / 2, -2}}, {"edge1", {a, 0, 0}}, {"edge2", {0, a, 0}}}},
              {"emission", {{"radiance", 1.0}, {"two_sided", true}}}};
  if (!motion.is_null()) obj["motion"] = motion;
  return {{"film", {{"resolution", {64, 8}}}},
          {"camera", {{"type", "pinhole"}, {"fov", 2 * std::atan(0.0625) * 180 / kPiD}, {"exposure", 1.0}}},
          {"objects", {obj}}};
}

// Fraction of pixel [x0, x1] × (rows inside the square) covered, averaged over the exposure, for
// the square's x-extent moving from [c0 - a/2, c0 + a/2] by D: integrate the overlap length over
// the shift exactly (it is piecewise linear in the shift) with a fine midpoint rule.
double analytic_coverage(double x0, double x1, double c0, double a, double D) {
  const int n = 20000;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    double s = D * (i + 0.5) / n;
    double lo = std::max(x0, c0 - a / 2 + s), hi = std::min(x1, c0 + a / 2 + s);
    sum += std::max(0.0, hi - lo);
  }
  return sum / n / (x1 - x0);
}

}  // namespace

TEST_CASE("motion blur: a square moving at constant velocity renders its time-averaged coverage", "[motion]") {
  const double a = 0.5, D = 0.6;
  auto s = scene_from(square_scene({{"velocity", {D, 0, 0}}}, a));
  REQUIRE(s->objects[0].instanced);
  const int spp = 256;
  Image img = render_scene(*s, spp);
  // Rows 3 and 4 lie inside the square's vertical extent (|y| < 0.25 ↔ rows 2..5 of 8 at 1/32 per
  // row... rows 0..7 span y ∈ [-0.125, 0.125]): the whole film height is inside it.
  double worst = 0, mean_abs = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double x0 = -1 + x / 32.0, x1 = -1 + (x + 1) / 32.0;
      // Centred at 0 at mid-exposure: at shutter open the centre is at -D/2.
      double expected = analytic_coverage(x0, x1, -D / 2, a, D);
      double got = luminance(img, x, y);
      // Per sample the estimate is 0 or the emitter's luminance estimated from four wavelengths
      // (relative sd ≈ 4 %); with 256 stratified samples the pixel's sd is ≤ sqrt(c(1−c)/256) +
      // 0.04/16 ≤ 0.034: 3 sd per pixel (measured worst 0.025), and the mean error over 512 pixels
      // within 0.01 (measured 0.003); halving the travel or shifting it by T/2 errs by > 0.2.
      worst = std::max(worst, std::abs(got - expected));
      mean_abs += std::abs(got - expected);
      ++n;
      INFO("pixel " << x << "," << y << ": expected " << expected << " got " << got);
      CHECK(std::abs(got - expected) < 0.1);
    }
  mean_abs /= n;
  INFO("worst " << worst << ", mean abs error " << mean_abs);
  CHECK(mean_abs < 0.01);
  // A static square would be a hard edge: make sure the test can tell the difference.
  auto st = scene_from(square_scene(nullptr, a));
  Image simg = render_scene(*st, 16);
  CHECK(luminance(simg, 20, 4) == Approx(0).margin(1e-6));  // x ≈ -0.36: outside the static square
  CHECK(luminance(img, 20, 4) > 0.2);                        // but covered part of the time when moving
}

TEST_CASE("keyframed motion matches the same motion given as a velocity", "[motion]") {
  json kf = {{"keyframes",
              {{{"time", -0.5}, {"transform", {{{"translate", {-0.3, 0, 0}}}}}},
               {{"time", 0.5}, {"transform", {{{"translate", {0.3, 0, 0}}}}}}}}};
  auto a = scene_from(square_scene({{"velocity", {0.6, 0, 0}}}));
  auto b = scene_from(square_scene(kf));
  Image ia = render_scene(*a, 64), ib = render_scene(*b, 64);
  double diff = 0;
  for (size_t i = 0; i < ia.data.size(); ++i) diff = std::max(diff, double(std::abs(ia.data[i] - ib.data[i])));
  // Same geometry at every time and the same samples: equal up to float rounding of the matrices.
  CHECK(diff < 1e-3);
}

TEST_CASE("keyframed rotations turn rigidly: no shrinking between keyframes", "[motion]") {
  // Two keyframes a quarter turn apart about y, at shutter open and close, plus a scale of 2 and a
  // translation that must interpolate alongside. Lerping the matrices would shrink the object to
  // cos 45° = 0.71 of its size at mid-exposure; by parts (translation, slerp, stretch) it stays a
  // scaled rotation, within Embree's piecewise-linear steps (≤ 2° apart: 1 − cos 1° = 1.5e-4).
  json kf = {{"keyframes",
              {{{"time", -0.5}, {"transform", {{{"scale", {2}}}, {{"translate", {1, 0, 0}}}}}},
               {{"time", 0.5}, {"transform", {{{"scale", {2}}}, {{"rotate", {90, 0, 1, 0}}}, {{"translate", {0, 1, 0}}}}}}}}};
  auto s = scene_from(square_scene(kf));
  const Motion& m = s->object(0).motion;
  CHECK(m.steps().size() >= 46);  // 90° in steps of at most 2°
  for (float t : {0.f, 0.1f, 0.25f, 0.5f, 0.77f, 1.f}) {
    Affine a = m.at(t);
    Vec3 c0{a.m[0], a.m[4], a.m[8]}, c1{a.m[1], a.m[5], a.m[9]}, c2{a.m[2], a.m[6], a.m[10]};
    INFO("t = " << t << ": column lengths " << length(c0) << " " << length(c1) << " " << length(c2));
    CHECK(std::abs(length(c0) - 2) < 2 * 2e-4);
    CHECK(std::abs(length(c1) - 2) < 2 * 2e-4);
    CHECK(std::abs(length(c2) - 2) < 2 * 2e-4);
    CHECK(std::abs(dot(c0, c2)) < 4 * 2e-4);
    float angle = std::atan2(a.m[2], a.m[0]) * 180 / kPi;  // R_y(θ): m[2] = sin θ, m[0] = cos θ
    CHECK(angle == Approx(90 * t).margin(0.05));
    Vec3 tr{a.m[3], a.m[7], a.m[11]};
    CHECK(tr.x == Approx(1 - t).margin(1e-5));
    CHECK(tr.y == Approx(t).margin(1e-5));
  }
}
