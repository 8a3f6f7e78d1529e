// Ray-traced focus-sweep PSFs against the analytic PSF generator. A small emitter sphere, placed by
// the camera's dictionary at slope s with image motion m, is rendered by the focus-sweep camera
// (compensated, diopter-linear); its image must be the analytic φ_{s,m} convolved with the
// emitter's own image (a uniform disc), to within the Monte Carlo error of the render.
#include <catch2/catch.hpp>

#include <fstream>

#include "camera/focus_sweep_psf.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

constexpr int kSize = 61;        // film and PSF size (odd: the optical axis is a pixel centre)
constexpr int kFine = 3;         // analytic supersampling factor (odd, so fine and coarse centres align)
constexpr double kDc = 1.5;      // sweep centre, diopters (the scene's 1 m → 0.5 m)
constexpr double kPitchOverV = 1e-5 * (20 - kDc);  // k_ref = p / v_ref

struct Setup {
  std::string bokeh;
  double A, s;
  Vec2 m;
  double source_radius;  // metres
};

json scene_for(const Setup& c) {
  std::ifstream in(std::string(SWEEP_SOURCE_DIR) + "/scenes/point_source.json");
  json j = json::parse(in);
  j["film"]["resolution"] = {kSize, kSize};
  j["camera"]["sensor_width"] = 1e-5 * kSize;
  j["camera"].erase("f_number");
  j["camera"]["aperture_diameter"] = c.A * kPitchOverV;  // A = D / k_ref
  // "image:FILE" as the CLI spells it; every other bokeh by its type name.
  if (c.bokeh.rfind("image:", 0) == 0) j["camera"]["bokeh"] = {{"type", "image"}, {"file", c.bokeh.substr(6)}};
  else j["camera"]["bokeh"] = {{"type", c.bokeh}};
  j["objects"][0]["shape"]["radius"] = c.source_radius;
  j["objects"][0]["placement"] = {{"s", c.s}, {"m", {c.m.x, c.m.y}}};
  return j;
}

// The analytic PSF of the extended source: φ on a grid 5× finer, convolved with the source's
// image (a uniform disc of diameter 2r/(z·k_ref) px, area-sampled on the fine grid), binned 3 × 3.
// Convolving on the fine grid keeps the extra blur of pixel-sampling both factors at 1/3 px.
std::vector<double> analytic(const Setup& c) {
  PsfParams p;
  p.bokeh = make_bokeh_from_spec(c.bokeh);
  p.bokeh_spec = c.bokeh;
  p.A = c.A * kFine;
  p.w = 1;
  p.T = 1;
  p.s = c.s;
  p.m = c.m * float(kFine);
  p.width = p.height = kSize * kFine;
  Image fine = render_psf(p);
  const int F = kSize * kFine;
  double z = 1 / (kDc + c.s);
  double rad = c.source_radius / (z * kPitchOverV) * kFine;  // source image radius, fine px
  int kr = int(std::ceil(rad)) + 1;
  std::vector<double> ker;
  double ksum = 0;
  for (int dy = -kr; dy <= kr; ++dy)
    for (int dx = -kr; dx <= kr; ++dx) {
      int in = 0;
      for (int sy = 0; sy < 8; ++sy)
        for (int sx = 0; sx < 8; ++sx)
          in += sqr(dx + (sx + 0.5) / 8 - 0.5) + sqr(dy + (sy + 0.5) / 8 - 0.5) <= rad * rad;
      ker.push_back(in / 64.0);
      ksum += in / 64.0;
    }
  std::vector<double> out(kSize * kSize, 0.0);
  const int kw = 2 * kr + 1;
  for (int y = 0; y < F; ++y)
    for (int x = 0; x < F; ++x) {
      double v = fine.at(x, y, 0);
      if (v == 0) continue;
      for (int dy = -kr; dy <= kr; ++dy)
        for (int dx = -kr; dx <= kr; ++dx) {
          int X = x + dx, Y = y + dy;
          if (X < 0 || Y < 0 || X >= F || Y >= F) continue;
          out[(Y / kFine) * kSize + X / kFine] += v * ker[(dy + kr) * kw + dx + kr] / ksum;
        }
    }
  return out;
}

struct Comparison {
  double l1, expected_noise;
};

// The rendered image as the fraction q of each pixel's samples that hit the emitter (emitted
// luminance 1, colour space xyz: G holds Y), and their sum.
std::vector<double> rendered_fraction(const Setup& c, int spp, double* sum) {
  auto scene = scene_from(scene_for(c));
  Image img = render_scene(*scene, spp);
  std::vector<double> q(kSize * kSize);
  *sum = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      q[y * kSize + x] = img.at(x, y, img.channel_index("G"));
      *sum += q[y * kSize + x];
    }
  return q;
}

Comparison compare(const Setup& c, int spp, const std::vector<double>& ref) {
  double sq;
  std::vector<double> q = rendered_fraction(c, spp, &sq);
  double l1 = 0, noise = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    l1 += std::abs(q[i] / sq - ref[i]);
    // Binomial error of the hit fraction, expected |error| = sqrt(2/π)·σ (independent samples; the
    // stratified sampler does better).
    double qi = ref[i] * sq;
    noise += std::sqrt(2 / kPiD) * std::sqrt(std::max(0.0, qi * (1 - qi)) / spp);
  }
  return {l1, noise / sq};
}

void check_case(const Setup& c, int spp) {
  auto ref = analytic(c);
  Comparison cmp = compare(c, spp, ref);
  // L1 is a sum of ~500 pixels' independent errors, so it concentrates near its expectation (relative
  // sd ≈ 4 %): 1.25 × the binomial expectation is many standard deviations, and the stratified
  // sampler lands below the expectation (measured 0.85-0.95 of it). 0.01 covers the generator's time
  // steps and the emitter's disc model (a sphere images to a uniform disc to first order).
  double tol = 1.25 * cmp.expected_noise + 0.01;
  // The test must be able to fail: the other bokeh's analytic PSF at the same (s, m) lies farther
  // from this one than the tolerance.
  Setup other = c;
  other.bokeh = c.bokeh == "disc" ? "bowl" : "disc";
  auto wrong = analytic(other);
  double l1_other = 0;
  for (size_t i = 0; i < ref.size(); ++i) l1_other += std::abs(ref[i] - wrong[i]);
  WARN(c.bokeh << " s=" << c.s << " m=(" << c.m.x << "," << c.m.y << ") at " << spp << " spp: L1 " << cmp.l1
               << ", tolerance " << tol << " (expected noise " << cmp.expected_noise << "), L1 between the bokehs' analytic PSFs "
               << l1_other);
  CHECK(cmp.l1 < tol);
  CHECK(l1_other > tol);
}

// A = 24 px keeps the film small; M = A·w for the bowl, A·w/√3 for the disc, S = 1. The emitter
// (r = 0.22 mm) images to a disc of ~3.6 px at s = 0.
constexpr double kA = 24, kS = 1, kR = 2.2e-4;

}  // namespace

TEST_CASE("rendered focus-sweep PSFs match the analytic PSF at the range corner s = S/2, m = M/2 vertical", "[focus_sweep][psf_render][slow_sanitized]") {
  for (std::string bokeh : {"disc", "bowl"}) {
    const double M = bokeh == "bowl" ? kA : kA / std::sqrt(3.0);
    check_case({bokeh, kA, kS / 2, {0, float(M / 2)}, kR}, 4096);
  }
}

TEST_CASE("rendered focus-sweep PSFs match the analytic PSF at all four (s, m) cases", "[focus_sweep][psf_render][heavy]") {
  for (std::string bokeh : {"disc", "bowl"}) {
    const double M = bokeh == "bowl" ? kA : kA / std::sqrt(3.0);
    const Setup cases[] = {{bokeh, kA, 0, {0, 0}, kR},
                           {bokeh, kA, kS / 2, {0, 0}, kR},
                           {bokeh, kA, 0, {float(M / 2), 0}, kR},
                           {bokeh, kA, kS / 2, {0, float(M / 2)}, kR}};
    for (const Setup& c : cases) check_case(c, 16384);
  }
}

namespace {
// The horizontal and vertical profiles through the PSF's origin pixel (the paper's Fig. 5 plots)
// within `half` pixels of it, each normalised to unit sum, and the L1 distance between them.
double profile_mismatch(const std::vector<double>& v, int half) {
  const int c = kSize / 2;
  double sh = 0, sv = 0;
  for (int i = c - half; i <= c + half; ++i) {
    sh += v[c * kSize + i];
    sv += v[i * kSize + c];
  }
  double l1 = 0;
  for (int i = c - half; i <= c + half; ++i) l1 += std::abs(v[c * kSize + i] / sh - v[i * kSize + c] / sv);
  return l1;
}
}  // namespace

TEST_CASE("Fig. 5: a vertically moving point's PSF has matching horizontal and vertical profiles with the bowl, not the disc", "[focus_sweep][psf_render][slow_sanitized]") {
  // Both bokehs at the same speed, the edge of the disc's range (m = A·w/(2√3), vertical), s = 0,
  // as in the paper's Fig. 4/5. Profiles are compared within A/4 of the centre, the 1/|x| core the
  // bowl makes motion-invariant. (At the bowl's own range edge |m| = A·w/2 and T = 1 both bokehs'
  // profiles part in the tails: the paper's tail clipping; with A = 100 the full-profile mismatch is
  // 1.07 for the disc and 0.68 for the bowl there.)
  double rendered[2], exact[2];
  int k = 0;
  const double m = kA / std::sqrt(3.0) / 2;
  const int half = int(kA / 4);
  for (std::string bokeh : {"disc", "bowl"}) {
    Setup c{bokeh, kA, 0, {0, float(m)}, kR};
    auto ref = analytic(c);
    auto scene = scene_from(scene_for(c));
    Image img = render_scene(*scene, 4096);
    std::vector<double> q(kSize * kSize);
    for (int i = 0; i < kSize * kSize; ++i) q[i] = img.data[size_t(i) * 3 + img.channel_index("G")];
    rendered[k] = profile_mismatch(q, half);
    exact[k] = profile_mismatch(ref, half);
    WARN(bokeh << ": L1 between the horizontal and vertical profiles: rendered " << rendered[k] << ", analytic " << exact[k]);
    ++k;
  }
  // Analytic: the bowl's profiles agree far better than the disc's (measured here 0.10 against 0.20,
  // the emitter's 3.6 px disc softening both; for a point at A = 100 it is 0.053 against 0.145).
  CHECK(exact[1] < 0.6 * exact[0]);
  // Rendered: the same ordering, and each within 0.05 of the analytic mismatch (13 pixels of a
  // profile lit by ~10³ hits each at 4096 spp: normalised L1 noise ≈ 0.02).
  CHECK(rendered[1] < rendered[0]);
  CHECK(rendered[0] == Approx(exact[0]).margin(0.05));
  CHECK(rendered[1] == Approx(exact[1]).margin(0.05));
}

TEST_CASE("an L-shaped image bokeh renders with the analytic PSF's orientation, not its point reflection", "[focus_sweep][psf_render][slow_sanitized]") {
  // Radial bokehs cannot show a flipped lens or a mirrored mask. An L-shaped mask at s = S/2 (the
  // focus never reaches the point, so every instant contributes the bokeh in one orientation) gives
  // an asymmetric PSF: the render must match it, and be farther than the tolerance from its
  // reflection through the centre and from its mirror images in x and in y (a lost lens-y flip).
  std::string dir = temp_dir("l_bokeh");
  Image mask(16, 16, {"Y"});
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) mask.at(x, y, 0) = (x < 5 || y >= 11) ? 1.f : 0.f;
  write_exr(dir + "/L.exr", mask);
  Setup c{"image:" + dir + "/L.exr", kA, kS / 2, {0, 0}, kR};
  const int spp = 2048;
  auto ref = analytic(c);
  double sq;
  std::vector<double> q = rendered_fraction(c, spp, &sq);
  double l1 = 0, l1_reflected = 0, l1_mirror_x = 0, l1_mirror_y = 0, noise = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      size_t i = size_t(y) * kSize + x, r = size_t(kSize - 1 - y) * kSize + (kSize - 1 - x);
      l1 += std::abs(q[i] / sq - ref[i]);
      l1_reflected += std::abs(q[i] / sq - ref[r]);
      l1_mirror_x += std::abs(q[i] / sq - ref[size_t(y) * kSize + (kSize - 1 - x)]);
      l1_mirror_y += std::abs(q[i] / sq - ref[size_t(kSize - 1 - y) * kSize + x]);
      double qi = ref[i] * sq;
      noise += std::sqrt(2 / kPiD) * std::sqrt(std::max(0.0, qi * (1 - qi)) / spp);
    }
  double tol = 1.25 * noise / sq + 0.01;  // as in check_case
  WARN("L bokeh: L1 " << l1 << ", against the point reflection " << l1_reflected << ", the x mirror " << l1_mirror_x
                      << ", the y mirror " << l1_mirror_y << ", tolerance " << tol);
  CHECK(l1 < tol);
  CHECK(l1_reflected > 2 * tol);
  CHECK(l1_mirror_x > 2 * tol);
  CHECK(l1_mirror_y > 2 * tol);
}
