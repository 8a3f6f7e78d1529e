// The image bokeh: a synthetic transmittance mask written to a temporary EXR, sampled against the
// exact masses τ·area(bin ∩ disc)/∫τ of bins finer than its cells (so the rim cells' in-cell
// sampling is tested too).
#include <catch2/catch.hpp>

#include <filesystem>

#include "camera/disc_area.h"
#include "renderer/image_io.h"
#include "tests/camera/bokeh_checks.h"

using namespace sweep;
using namespace sweep::test;

namespace {

struct Mask {
  int w = 12, h = 10;
  std::vector<float> tau;
  std::string path;
  Mask() : tau(size_t(w) * h) {
    Image img(w, h, {"Y"});
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        // An asymmetric pattern with some opaque cells, so a flipped or transposed mapping fails.
        float v = ((i * 7 + j * 3) % 5) / 4.f;
        if (i == 2 && j == 7) v = 0;
        img.at(i, j, 0) = tau[size_t(j) * w + i] = v;
      }
    path = (std::filesystem::temp_directory_path() / ("sweep_test_mask_" + std::to_string(::getpid()) + ".exr")).string();
    write_exr(path, img);
  }
  ~Mask() { std::filesystem::remove(path); }
  double cell_x(double x) const { return (x + 1) / 2 * w; }
};

}  // namespace

TEST_CASE("image bokeh samples its transmittance exactly, zero outside the disc", "[bokeh][chi2]") {
  Mask m;
  auto b = make_bokeh_from_spec("image:" + m.path);
  double integral = 0;
  for (int j = 0; j < m.h; ++j)
    for (int i = 0; i < m.w; ++i)
      integral += m.tau[size_t(j) * m.w + i] * disc_rect_area(1, -1 + 2.0 * i / m.w, -1 + 2.0 * (i + 1) / m.w,
                                                              -1 + 2.0 * j / m.h, -1 + 2.0 * (j + 1) / m.h);
  Pcg32 rng(41);
  // Three bins per cell in each direction: each bin lies in one cell, with a known mass.
  Chi2Domain d{-1, 1, -1, 1, 3 * m.w, 3 * m.h};
  auto r = chi2_test(d, kBokehSamples, [&]() -> std::optional<Vec2> {
    Vec2 p = b->sample({rng.next_float(), rng.next_float()}).p;
    if (double(p.x) * p.x + double(p.y) * p.y > 1 + 1e-6) return std::nullopt;  // outside the disc: a failure
    return p;
  }, [&](double x0, double x1, double y0, double y1) {
    int i = std::clamp(int(m.cell_x(0.5 * (x0 + x1))), 0, m.w - 1);
    int j = std::clamp(int((0.5 * (y0 + y1) + 1) / 2 * m.h), 0, m.h - 1);
    return m.tau[size_t(j) * m.w + i] * disc_rect_area(1, x0, x1, y0, y1) / integral;
  });
  print_p("image", r);
  INFO(r.summary());
  CHECK(r.p_value > kBokehAlpha);
  // Efficiency is the mean transmittance over the disc; weights carry it. The plugin sums the same
  // cell areas in the same double arithmetic (1e-9); weights are floats (6e-8, so 1e-6); τ is
  // stored as float in both (1e-6).
  CHECK(b->efficiency() == Approx(integral / kPiD).epsilon(1e-9));
  CHECK(mean_weight(*b, 43) == Approx(integral / kPiD).epsilon(1e-6));
  // Cell (2, 7) is opaque, its neighbour (3, 7) is not; the density follows the rows downward.
  auto centre = [&](int i, int j) { return Vec2{float(-1 + (2 * i + 1.0) / m.w), float(-1 + (2 * j + 1.0) / m.h)}; };
  CHECK(b->density(centre(2, 7)) == 0);
  CHECK(b->density(centre(3, 7)) == Approx(m.tau[7 * m.w + 3] / integral).epsilon(1e-6));
  CHECK(b->density({0.99f, 0.99f}) == 0);
}

TEST_CASE("image bokeh rejects a missing file", "[bokeh][cli]") {
  CHECK_THROWS_AS(make_bokeh_from_spec("image:/nonexistent/mask.png"), InputError);
}
