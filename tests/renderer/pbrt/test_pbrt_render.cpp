// Renders of the bundled pbrt-v4 scenes (scenes/pbrt/), imported by renderer/pbrt/ and rendered by
// Sweep, against pbrt-v4's own renders (the Cornell pair) or an analytic expectation (our own
// scenes). scripts/pbrt_compare.py makes the full 1024-spp, block-by-block comparison
// (docs/pbrt-import.md).
#include <catch2/catch.hpp>

#include <cmath>

#include "renderer/pbrt/translate.h"
#include "renderer/scene.h"
#include "tests/support/scenes.h"

using namespace sweep;
using nlohmann::json;

namespace {

std::string scene_path(const std::string& name) { return std::string(SWEEP_SOURCE_DIR) + "/scenes/pbrt/" + name; }

json imported(const std::string& name) { return pbrt::import_pbrt(scene_path(name), {std::string(SWEEP_SOURCE_DIR) + "/scenes/pbrt", false, ""}).scene; }

Image render_json(const json& j, int spp, uint64_t seed = 0) {
  auto s = load_scene_json(j, scene_path("x.json"));
  return test::render_scene(*s, spp, 0, seed);
}

std::array<double, 3> mean_rgb(const Image& img, int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = img.width;
  if (y1 < 0) y1 = img.height;
  std::array<double, 3> m{0, 0, 0};
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) m[c] += img.at(x, y, c);
  for (double& v : m) v /= double(x1 - x0) * (y1 - y0);
  return m;
}

// pbrt-v4's 1024-spp means (measured by issue #16 with pbrt-v4 commit 5f7a606; its renders are not part of the repository), and the
// mean of the emitter's interior pixels in pbrt's static render (cornell_static_1024.exr, the
// light's pixels eroded by 2 px, measured with numpy): pbrt's own round trip of RGB L [17 12 4].
constexpr double kPbrtStatic[3] = {0.33663, 0.21964, 0.06344};
constexpr double kPbrtMotion[3] = {0.33703, 0.21997, 0.06359};
constexpr double kPbrtLight[3] = {17.000, 11.996, 3.9933};

// Sweep's round trip of an emitter's RGB [17 12 4] (times D65): a flat emitter filling the film.
std::array<double, 3> sweep_light_round_trip() {
  json j = {{"film", {{"resolution", {8, 8}}}},
            {"camera", {{"type", "pinhole"}, {"fov", 20}, {"look_at", {{"eye", {0, 0, 1}}, {"target", {0, 0, 0}}}}}},
            {"objects", {{{"name", "e"}, {"shape", {{"type", "quad"}, {"corner", {-5, -5, 0}}, {"edge1", {10, 0, 0}}, {"edge2", {0, 10, 0}}}},
                          {"material", {{"type", "diffuse"}, {"reflectance", 0}}},
                          {"emission", {{"radiance", {{"rgb", {17, 12, 4}}, {"scale", 1}}}}}}}}};
  return mean_rgb(render_json(j, 256));
}

// spp 32 (the default suite) or 1024 (heavy, pbrt's own count). Measured over four seeds at 32 spp,
// the frame mean's standard deviation is 0.014 / 0.038 / 0.11 % in R / G / B (blue is dim, and a
// third of it comes from the light's edge pixels, where the filter weights vary most); at 1024 spp
// it is 1/sqrt(32) of that, 0.02 % in B.
void check_cornell(const std::string& file, const double* pbrt, int spp) {
  Image img = render_json(imported(file), spp);
  auto m = mean_rgb(img);
  auto light = sweep_light_round_trip();
  const bool full = spp >= 1024;
  for (int c = 0; c < 3; ++c) {
    double rel = m[c] / pbrt[c] - 1;
    // The emitter's upsampling alone: Sweep's fit returns the RGB it is given to 1e-4 (#16; its
    // old table lost 0.05 / 0.2 / 0.6 % of R / G / B), pbrt's table loses 0 / 0.03 / 0.17 %.
    double emitter = light[c] / kPbrtLight[c] - 1;
    INFO(file << " at " << spp << " spp, channel " << c << ": Sweep " << m[c] << ", pbrt " << pbrt[c] << ", relative " << rel
              << ", emitter ratio " << emitter);
    // Divided by the emitters' ratio, the images agree (measured at 1024 spp: 0.01 / 0.02 / 0.05 %):
    // 0.15 % is far below any mistranslation (a wrong fov, filter radius, handedness or light side
    // moves the mean by percent) and above 3.5 sigma of the mean, except B at 32 spp (0.5 %).
    CHECK(std::fabs((1 + rel) / (1 + emitter) - 1) < (c == 2 && !full ? 0.005 : 0.0015));
    // Uncorrected: the 0.25 % per channel at 1024 spp (measured +0.01 / +0.05 / +0.23 %; most
    // of B's is pbrt's own, whose table renders this light 0.17 % low; before #16 B was -0.45 %).
    // At 32 spp B's noise allows only 0.23 % + 3.5 sigma = 0.6 %.
    CHECK(std::fabs(rel) < (c == 2 && !full ? 0.006 : 0.0025));
  }
}

// The form factor from a floor point to a parallel square light of half-side a at height h,
// signed corner decomposition of the point-to-rectangle view factor (Howell's catalogue, B-3).
double corner(double X, double Y) {
  return (X / std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) +
          Y / std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y))) / (2 * M_PI);
}
double view_factor(double x, double z, double a, double h) {
  return corner((a - x) / h, (a - z) / h) + corner((a + x) / h, (a - z) / h) + corner((a - x) / h, (a + z) / h) +
         corner((a + x) / h, (a + z) / h);
}

}  // namespace

TEST_CASE("pbrt cornell_static imported matches pbrt-v4's mean RGB", "[pbrt][render]") {
  check_cornell("cornell_static.pbrt", kPbrtStatic, 32);
}

TEST_CASE("pbrt cornell_motion imported matches pbrt-v4's mean RGB", "[pbrt][render]") {
  check_cornell("cornell_motion.pbrt", kPbrtMotion, 32);
}

TEST_CASE("pbrt cornell scenes at pbrt's 1024 spp: mean RGB within 0.25 percent per channel", "[pbrt][render][heavy]") {
  check_cornell("cornell_static.pbrt", kPbrtStatic, 1024);
  check_cornell("cornell_motion.pbrt", kPbrtMotion, 1024);
}

TEST_CASE("pbrt room: direct light on the floor is rho L F with F the analytic view factor", "[pbrt][render]") {
  // room.pbrt seen from 1 m above the floor's centre, looking down, one bounce: every floor pixel
  // is 0.73 · 10 · F(x, z) for the 0.6 m square light 1.99 m up (white: RGB alike).
  json j = imported("room.pbrt");
  j["integrator"]["max_depth"] = 1;
  j["film"]["resolution"] = {64, 64};
  j["film"]["filter"] = {{"type", "box"}, {"radius", 0.5}};
  j["camera"] = {{"type", "pinhole"}, {"fov", 60}, {"look_at", {{"eye", {0, 1, 0}}, {"target", {0, 0, 0}}, {"up", {0, 0, -1}}}}};
  Image img = render_json(j, 64);
  const double t = std::tan(M_PI / 6);
  double sum_r = 0, sum_e = 0, worst = 0;
  for (int by = 0; by < 8; ++by)
    for (int bx = 0; bx < 8; ++bx) {
      double br = 0, be = 0;
      for (int y = by * 8; y < by * 8 + 8; ++y)
        for (int x = bx * 8; x < bx * 8 + 8; ++x) {
          double wx = (x + 0.5 - 32) / 32 * t, wz = (y + 0.5 - 32) / 32 * t;
          be += 0.73 * 10 * view_factor(wx, wz, 0.3, 1.99);
          br += test::luminance(img, x, y);
        }
      worst = std::max(worst, std::fabs(br / be - 1));
      sum_r += br;
      sum_e += be;
    }
  INFO("rendered / analytic: " << sum_r / sum_e << ", worst 8x8 block " << worst);
  // Light sampling of a square light: ~2 % per pixel at 64 spp, 0.03 % over the image; 0.5 %
  // leaves room for the white emitter's round trip (0.1 %) and the box filter's curvature term.
  CHECK(std::fabs(sum_r / sum_e - 1) < 0.005);
  CHECK(worst < 0.02);
}

TEST_CASE("pbrt moving sphere and thin lens: the streak is 2r / (v T) of the sphere's radiance", "[pbrt][render]") {
  Image img = render_json(imported("moving_sphere.pbrt"), 256);
  // Middle row, |x| <= 29 px from the centre (the streak runs 60 px either way: ends excluded).
  auto m = mean_rgb(img, 64 - 29, 16, 64 + 30, 17);
  // 0.2 of a white radiance of 1, less the chord's average over the pixel's height (box filter,
  // r = 10 px): 1 − 1/(24 r²) = −0.04 %. Noise of 59 pixels at 256 spp: ~0.3 %.
  for (int c = 0; c < 3; ++c) CHECK(m[c] == Approx(0.2 * (1 - 1.0 / 2400)).epsilon(0.01));
  // Off the path, two radii above the centre line, nothing.
  CHECK(mean_rgb(img, 0, 0, 129, 4)[1] == 0);
}

TEST_CASE("pbrt glass and conductor spheres in a white furnace: 1 and the Fresnel R0", "[pbrt][render]") {
  Image img = render_json(imported("spheres.pbrt"), 256);
  // Glass: 1.6 m per 32 px; the left sphere's centre is at column 64 − 1.1 / 0.0502 ≈ 42.
  auto g = mean_rgb(img, 30, 20, 54, 44);
  // Dispersion (hero wavelength alone through glass) makes it noisy: ~0.5 % at 256 spp here.
  for (int c = 0; c < 3; ++c) CHECK(g[c] == Approx(1).epsilon(0.015));
  // Conductor n = 1.5, k = 3 seen head-on at its centre (column ≈ 86, rows 31-32).
  auto k = mean_rgb(img, 85, 31, 88, 33);
  const double r0 = (0.25 + 9) / (6.25 + 9);
  for (int c = 0; c < 3; ++c) CHECK(k[c] == Approx(r0).epsilon(0.005));
}

TEST_CASE("pbrt image-textured quad shows its texels' linear reflectance, bilinearly filtered", "[pbrt][render]") {
  Image img = render_json(imported("textured_quad.pbrt"), 16);
  // The texture's 8-bit sRGB values (scenes/pbrt/checker_4x4.png, top row first).
  const int v[4][4][3] = {{{230, 230, 230}, {40, 40, 40}, {200, 60, 60}, {128, 128, 128}},
                          {{60, 200, 60}, {250, 250, 250}, {20, 20, 20}, {60, 60, 200}},
                          {{180, 180, 180}, {90, 90, 90}, {10, 10, 10}, {220, 220, 100}},
                          {{100, 100, 100}, {160, 160, 160}, {240, 240, 240}, {5, 5, 5}}};
  auto lin = [&](int i, int j, int c) {
    double s = v[((j % 4) + 4) % 4][((i % 4) + 4) % 4][c] / 255.0;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
  };
  const double k = 32 / (3 * std::tan(M_PI / 8));  // pixels per metre on the quad
  double abs_err[3] = {0, 0, 0};
  int n = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      double wx = (x + 0.5 - 32) / k, wy = (32 - (y + 0.5)) / k;
      if (std::fabs(wx) > 0.95 || std::fabs(wy) > 0.95) continue;
      // uv (0,0) at the quad's (−1, −1): the image's bottom-left; texel centres at (i + ½)/4.
      double s = (wx + 1) / 2 * 4 - 0.5, t = (1 - (wy + 1) / 2) * 4 - 0.5;
      int i0 = int(std::floor(s)), j0 = int(std::floor(t));
      double fs = s - i0, ft = t - j0;
      for (int c = 0; c < 3; ++c) {
        double e = (1 - fs) * (1 - ft) * lin(i0, j0, c) + fs * (1 - ft) * lin(i0 + 1, j0, c) +
                   (1 - fs) * ft * lin(i0, j0 + 1, c) + fs * ft * lin(i0 + 1, j0 + 1, c);
        abs_err[c] += std::fabs(img.at(x, y, c) - e);
      }
      ++n;
    }
  // Measured 0.002 / 0.001 / 0.004 mean absolute error (the colour texels' wavelength noise at
  // 16 spp); a transposed, flipped or shifted texture gives 0.1 and more.
  for (double& e : abs_err) CHECK(e / n < 0.008);
}

TEST_CASE("pbrt instanced objects render as the same shapes written out", "[pbrt][render]") {
  json a = imported("instances.pbrt"), b = imported("instances_flat.pbrt");
  REQUIRE(a["objects"].size() == 7);
  REQUIRE(b["objects"].size() == 7);
  Image ia = render_json(a, 16), ib = render_json(b, 16);
  // The same geometry through two routes: pixels equal up to the transforms' rounding.
  double diff = 0;
  for (size_t i = 0; i < ia.data.size(); ++i) diff = std::max(diff, double(std::fabs(ia.data[i] - ib.data[i])));
  CHECK(diff < 1e-3);
  auto m = mean_rgb(ia);
  CHECK(m[0] > 0.5);  // not an empty frame: the floor under a white sky
}
