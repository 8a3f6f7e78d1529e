// The focus-sweep render of scenes/textured_plane.json (a natural image on a plane at s = 0 moving
// 30 px/s, bowl bokeh) must be, in expectation, the sharp image convolved with the analytic PSF
// φ_{0,(30,0)}: whatever the sampler does to lower the noise (joint Sobol' camera dimensions), it
// must not change the image. The test renders a centre crop of the film (same pixel pitch) with
// two seeds, builds the reference on a grid 3× finer (a pinhole image of the plane, point-sampled
// at the fine pixel centres, FFT-convolved with the fine analytic PSF and binned 3 × 3 into the
// render's box-filtered pixels) and requires the render's error to be what its Monte Carlo noise
// explains.
#include <catch2/catch.hpp>

#include <fstream>

#include "camera/focus_sweep_psf.h"
#include "post/convolve.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

constexpr int kFine = 3;               // reference supersampling (odd: fine and coarse centres align)
constexpr int kMargin = 48;            // coarse px of sharp image beyond the crop: PSF reach is 25 + 15
constexpr double kDc = 1.5;            // sweep centre, diopters
constexpr double kVref = 1 / (20 - kDc);  // sensor distance at the sweep centre (f = 50 mm)

json plane_scene() {
  std::ifstream in(std::string(SWEEP_SOURCE_DIR) + "/scenes/textured_plane.json");
  return json::parse(in);
}

json crop_scene(int n, const std::string& material) {
  json j = plane_scene();
  j["film"]["resolution"] = {n, n};
  j["camera"]["sensor_width"] = 1e-5 * n;
  j["objects"][0]["material"] = material;
  return j;
}

// The plane, still, through a pinhole with the focus sweep's pixel scale (focal length v_ref),
// kFine× finer and point-sampled: the sharp image at the fine pixel centres.
Image sharp_fine(int n_coarse, const std::string& material, int spp) {
  json j = plane_scene();
  const int n = n_coarse * kFine;
  j["film"]["resolution"] = {n, n};
  j["film"]["filter"] = {{"type", "box"}, {"radius", 1e-4}};
  j["camera"] = {{"type", "pinhole"}, {"look_at", j["camera"]["look_at"]}, {"focal_length", kVref}, {"sensor_width", 1e-5 * n_coarse}};
  j["objects"][0].erase("placement");
  j["objects"][0]["transform"] = json::array({{{"translate", {0, 0, -1 / kDc}}}});
  j["objects"][0]["material"] = material;
  return render_scene(*scene_from(j), spp, 0, 7);
}

// Reference for the central n × n crop: sharp ⊛ φ on the fine grid, binned kFine × kFine.
std::vector<float> reference(int n, const std::string& material, int sharp_spp) {
  const int nw = n + 2 * kMargin;
  Image sharp = sharp_fine(nw, material, sharp_spp);
  PsfParams p;
  p.bokeh = make_bokeh_from_spec("bowl");
  p.bokeh_spec = "bowl";
  p.A = 100 * kFine;
  p.s = 0;
  p.m = {30.f * kFine, 0};
  p.width = p.height = kFine * (2 * 42 + 1);
  Image psf = render_psf(p);
  post::Plane k(psf.width, psf.height, psf.plane(0));
  std::vector<float> ref(size_t(n) * n * 3);
  for (int c = 0; c < 3; ++c) {
    post::Plane x(sharp.width, sharp.height, sharp.plane(c));
    post::Plane b = post::convolve_plane(x, k, post::Boundary::Periodic);
    for (int y = 0; y < n; ++y)
      for (int xx = 0; xx < n; ++xx) {
        double s = 0;
        for (int dy = 0; dy < kFine; ++dy)
          for (int dx = 0; dx < kFine; ++dx) s += b.at((xx + kMargin) * kFine + dx, (y + kMargin) * kFine + dy);
        ref[(size_t(y) * n + xx) * 3 + c] = float(s / (kFine * kFine));
      }
  }
  return ref;
}

struct Comparison {
  double noise;      // per-pixel standard deviation of one render (two seeds' difference / √2)
  double rms_error;  // RMS of (mean of the two renders − reference)
  double mean_error; // mean of the same
};

Comparison compare(int n, int spp, const std::string& material, int sharp_spp) {
  auto scene = scene_from(crop_scene(n, material));
  Image a = render_scene(*scene, spp, 0, 1), b = render_scene(*scene, spp, 0, 2);
  std::vector<float> ref = reference(n, material, sharp_spp);
  double d2 = 0, e2 = 0, e1 = 0;
  const size_t m = ref.size();
  for (size_t i = 0; i < m; ++i) {
    double va = a.data[i], vb = b.data[i];
    d2 += sqr(va - vb);
    double e = 0.5 * (va + vb) - ref[i];
    e2 += e * e;
    e1 += e;
  }
  return {std::sqrt(d2 / double(m) / 2), std::sqrt(e2 / double(m)), e1 / double(m)};
}

void check(const Comparison& c, size_t values) {
  // The mean of two renders has noise σ/√2. Over 6912 independent pixel values (48² × RGB) the
  // RMS error estimates √(σ²/2 + bias²) to 0.9 %, so 1.05× the noise is 5 standard errors and lets
  // a bias of a third of the noise through at most. Measured at 1024 spp: ratio 1.003 (the
  // reference's own error, sharp-image noise after the blur and the 3× quadrature, is 8e-5);
  // rendering with A = 98 px against the A = 100 px PSF gives 1.13, motion along y instead of x 5.4.
  const double expected = c.noise / std::sqrt(2.0);
  INFO("noise " << c.noise << ", RMS error " << c.rms_error << ", expected " << expected << ", mean error " << c.mean_error);
  CHECK(c.rms_error < 1.05 * expected);
  // The mean error over all values: 4 standard errors.
  CHECK(std::abs(c.mean_error) < 4 * expected / std::sqrt(double(values)) + 2e-4);
}

}  // namespace

TEST_CASE("focus-sweep render of the textured plane is the sharp image convolved with the analytic PSF", "[camera][render][convergence][slow_sanitized]") {
  SECTION("unlit plane") {
    const int n = 48;
    check(compare(n, 1024, "unlit_camera", 16), size_t(n) * n * 3);
  }
  SECTION("diffuse plane under the uniform environment") {
    const int n = 48;
    check(compare(n, 1024, "camera", 16), size_t(n) * n * 3);
  }
}

TEST_CASE("full-size textured plane render equals the analytic PSF convolution", "[camera][render][convergence][heavy]") {
  // The whole 384² frame (its edges 64 px inside the plane's): about 4 CPU-minutes.
  const int n = 384;
  check(compare(n, 1024, "camera", 16), size_t(n) * n * 3);
}
