// The analytic PSF generator: normalisation, symmetries, determinism, the spatial limit of
// Eq. (15) against the paper's finite-T closed form (B.10), and the CLI's handling of bad input.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <tbb/global_control.h>

#include "renderer/image_io.h"
#include "tests/camera/psf_test_util.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("PSF has unit sum when the grid holds it, for every bokeh", "[psf]") {
  // A = 20, |s| <= 0.2, T = 1: bokeh radius <= 7 px, centre within |m|T/2 = 3.6 px: a 33 px grid holds it.
  for (const char* b : {"disc", "bowl", "clipped_bowl", "polygon:5"}) {
    auto img = render_psf(psf_params(b, 20, 1, 1, 0.2, {6, -4}, 33));
    INFO(b);
    // Radial bokehs are integrated exactly (annulus masses are exact, each pixel gets its share):
    // rounding only, plus float storage (~1e-7 per pixel, random sign). Point-sampled bokehs are
    // rescaled per step to their exact mass while inside the grid: the same bound holds.
    CHECK(psf_sum(img) == Approx(1).epsilon(1e-5));
    // The header's fraction is summed in double before float storage: rounding only.
    CHECK(img.metadata["sweep:psf.captured_fraction"].get<double>() == Approx(1).epsilon(1e-9));
    for (float v : img.data) REQUIRE(v >= 0);
  }
  // A grid smaller than the PSF loses the outside mass instead of renormalising it away: a 9 px grid
  // (±4.5 px) cannot hold bokehs of radius up to 7 px moving 3.6 px either way.
  auto clipped = render_psf(psf_params("disc", 20, 1, 1, 0.2, {6, -4}, 9));
  CHECK(psf_sum(clipped) < 0.9);
}

TEST_CASE("PSF header records every parameter", "[psf]") {
  auto p = psf_params("clipped_bowl", 20, 1.5, 0.8, 0.1, {3, 2}, 21);
  p.supersample = 3;
  auto img = render_psf(p);
  auto& md = img.metadata;
  CHECK(md["sweep:psf.bokeh"] == "clipped_bowl");
  CHECK(md["sweep:psf.A"].get<double>() == 20);
  CHECK(md["sweep:psf.w"].get<double>() == 1.5);
  CHECK(md["sweep:psf.T"].get<double>() == 0.8);
  CHECK(md["sweep:psf.s"].get<double>() == 0.1);
  CHECK(md["sweep:psf.m_x"].get<double>() == 3);
  CHECK(md["sweep:psf.m_y"].get<double>() == 2);
  CHECK(md["sweep:psf.supersample"] == 3);
  CHECK(md["sweep:psf.origin_x"] == 10);
  // The clipped bowl's light loss travels with the (unit-sum) PSF, as α − α²/4.
  CHECK(md["sweep:psf.bokeh_efficiency"].get<double>() == Approx(0.4375).epsilon(1e-12));  // rounding only
}

TEST_CASE("PSF symmetries: time reversal and point reflection of the motion", "[psf]") {
  // With the bokeh centre at +m·t, reversing time maps (s, m) to (−s, −m) with the same picture:
  // φ_{s,m}(x) = φ_{−s,−m}(x); a centrally symmetric bokeh adds φ_{s,m}(x) = φ_{s,−m}(−x), hence
  // φ_{s,m}(x) = φ_{−s,m}(−x). The brief's φ_{s,m}(x) = φ_{−s,−m}(−x) follows only when s = 0 or
  // m = 0 (checked last). Tolerance: the two sums add the same terms in another order (double),
  // then store floats: 1e-6 of the peak.
  for (const char* b : {"bowl", "disc", "polygon:6"}) {
    INFO(b);
    const double s = 0.3;
    const Vec2 m{5, -3};
    auto a = render_psf(psf_params(b, 20, 1, 1, s, m, 41));
    auto rev = render_psf(psf_params(b, 20, 1, 1, -s, {-m.x, -m.y}, 41));
    auto refl = render_psf(psf_params(b, 20, 1, 1, s, {-m.x, -m.y}, 41));
    double peak = *std::max_element(a.data.begin(), a.data.end());
    double worst_rev = 0, worst_refl = 0;
    for (int dy = -20; dy <= 20; ++dy)
      for (int dx = -20; dx <= 20; ++dx) {
        worst_rev = std::max(worst_rev, std::abs(psf_at(a, dx, dy) - psf_at(rev, dx, dy)));
        worst_refl = std::max(worst_refl, std::abs(psf_at(a, dx, dy) - psf_at(refl, -dx, -dy)));
      }
    CHECK(worst_rev < 1e-6 * peak);
    CHECK(worst_refl < 1e-6 * peak);
    // And the PSF is not trivially symmetric: moving the point changes it by far more than that.
    double asym = 0;
    for (int dy = -20; dy <= 20; ++dy)
      for (int dx = -20; dx <= 20; ++dx) asym = std::max(asym, std::abs(psf_at(a, dx, dy) - psf_at(a, -dx, -dy)));
    CHECK(asym > 0.01 * peak);
  }
  auto a = render_psf(psf_params("bowl", 20, 1, 1, 0, {5, -3}, 41));
  auto b = render_psf(psf_params("bowl", 20, 1, 1, 0, {-5, 3}, 41));
  double worst = 0, peak = *std::max_element(a.data.begin(), a.data.end());
  for (int dy = -20; dy <= 20; ++dy)
    for (int dx = -20; dx <= 20; ++dx) worst = std::max(worst, std::abs(psf_at(a, dx, dy) - psf_at(b, -dx, -dy)));
  CHECK(worst < 1e-6 * peak);
}

TEST_CASE("PSF is bit-identical on one thread and on all", "[psf]") {
  auto p = psf_params("bowl", 30, 1, 1, 0.1, {10, 4}, 49);
  Image many = render_psf(p);
  Image one;
  {
    tbb::global_control only_one(tbb::global_control::max_allowed_parallelism, 1);
    one = render_psf(p);
  }
  CHECK(one.data == many.data);
}

namespace {
// The paper's Eq. (B.10): the exact bowl PSF (volume-T form) at a point x for s = 0, finite T,
// valid while both roots t0, t1 of q(t) lie inside the exposure.
double bowl_psf_b10(double A, double w, double T, Vec2 m, double x, double y) {
  double a = A * A * w * w / 4 - (m.x * m.x + m.y * m.y), b = 2 * (m.x * x + m.y * y), c = -(x * x + y * y);
  double D = std::sqrt(b * b - 4 * a * c), r = std::sqrt(-c);
  return 1 / (A * w * r) + (std::asin((b + 4 * c / T) / D) - std::asin((b - 4 * c / T) / D)) / (kPiD * A * w * r);
}
}  // namespace

TEST_CASE("bowl PSF approaches 1/(T A w |x|) for every motion (Eq. 15)", "[psf]") {
  // A = 20, w = 1, T = 16: the largest bokeh (radius 80 px) covers the tested pixels 4-12 px from
  // the centre at all times, so those pixels see the whole sweep.
  const double A = 20, w = 1, T = 16;
  for (Vec2 m : {Vec2{0, 0}, Vec2{8, 0}, Vec2{float(8 * std::cos(1.0)), float(8 * std::sin(1.0))}}) {
    auto img = render_psf(psf_params("bowl", A, w, T, 0, m, 31));
    double worst_b10 = 0, worst_limit = 0, bound_limit = 0;
    for (int dy = -12; dy <= 12; ++dy)
      for (int dx = -12; dx <= 12; ++dx) {
        double r = std::hypot(dx, dy);
        if (r < 4 || r > 12) continue;
        double scaled = psf_at(img, dx, dy) * T * A * w * r;  // the unit-sum file holds 1/(T·A·w·|x|)
        double b10 = bowl_psf_b10(A, w, T, m, dx, dy) * A * w * r;
        worst_b10 = std::max(worst_b10, std::abs(scaled - b10));
        worst_limit = std::max(worst_limit, std::abs(scaled - 1));
        bound_limit = std::max(bound_limit, std::abs(b10 - 1));
      }
    INFO("m = (" << m.x << ", " << m.y << "): |file·TAw|x| − B.10| <= " << worst_b10 << ", |· − 1| <= "
                 << worst_limit << " (B.10's own finite-T term: " << bound_limit << ")");
    std::printf("[eq15] m=(%g,%g): max |phi*T*A*w*|x| - B10| = %.4f, max |. - 1| = %.4f, B.10 finite-T term <= %.4f\n",
                m.x, m.y, worst_b10, worst_limit, bound_limit);
    // The pixel value is an area average of a 1/|x| profile (1/(24 r²) relative: 0.3 % at r = 4),
    // computed with time steps of at most 0.5 px of rim motion (the rim's kink in t as it crosses a
    // pixel: ~0.3 % measured): 1 % covers both.
    CHECK(worst_b10 < 0.01);
    // The limit 1 itself is approached within B.10's finite-T term plus that 1 %.
    CHECK(worst_limit < bound_limit + 0.01);
  }
}

namespace {
struct Run {
  int code;
  std::string err;
};
Run run_sweep(const std::string& args) {
  auto err = std::filesystem::temp_directory_path() / ("sweep_psf_cli_" + std::to_string(::getpid()) + ".txt");
  std::string cmd = std::string(SWEEP_BINARY) + " " + args + " 2> " + err.string() + " > /dev/null";
  int status = std::system(cmd.c_str());
  std::ifstream f(err);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::filesystem::remove(err);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}
}  // namespace

TEST_CASE("sweep psf: bad input is one line, exit 2, no file", "[psf][cli]") {
  auto out = std::filesystem::temp_directory_path() / ("sweep_psf_cli_" + std::to_string(::getpid()) + ".exr");
  std::filesystem::remove(out);
  for (const char* bad : {"--size -5", "--size 0x9", "--A nan", "--T 0", "--bokeh sphere", "--bokeh clipped_bowl:x",
                          "--bokeh polygon:2", "--m 1", "--s inf", "--supersample 0"}) {
    // A small valid PSF apart from the one bad flag.
    std::string args = std::string("psf --size 9 --A 10 ") + bad + " -o " + out.string();
    if (std::string(bad).rfind("--size", 0) == 0) args = std::string("psf --A 10 ") + bad + " -o " + out.string();
    if (std::string(bad).rfind("--A", 0) == 0) args = std::string("psf --size 9 ") + bad + " -o " + out.string();
    auto r = run_sweep(args);
    INFO(bad << ": " << r.err);
    CHECK(r.code == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(!std::filesystem::exists(out));
  }
  auto ok = run_sweep("psf --bokeh bowl --A 10 --w 1 --T 1 --s 0.2 --m 3,0 --size 15x11 -o " + out.string());
  INFO(ok.err);
  REQUIRE(ok.code == 0);
  Image img = read_image(out.string());
  CHECK(img.width == 15);
  CHECK(img.height == 11);
  CHECK(img.metadata["sweep:psf.A"].get<double>() == 10);
  std::filesystem::remove(out);
}
