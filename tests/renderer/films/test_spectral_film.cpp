// The spectral film (renderer/films/spectral.cpp): its bucket estimator against the exact bucket
// means (with and without terminated secondary wavelengths), a blackbody emitter seen directly
// against Planck's law, the buckets integrated against the CIE curves against the film's own R, G,
// B, the same R, G, B as the rgb film, and thread-count determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "renderer/base/film.h"
#include "renderer/scene.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

// ∫ f over [a, b] by the midpoint rule in steps of at most 0.01 nm (the spectra here are smooth
// or piecewise linear on a 1 nm / 5 nm grid: the rule's error is far below the tolerances).
template <class F>
double integrate(F f, double a, double b) {
  int n = std::max(1, int(std::ceil((b - a) / 0.01)));
  double h = (b - a) / n, s = 0;
  for (int i = 0; i < n; ++i) s += f(a + (i + 0.5) * h);
  return s * h;
}

std::vector<double> uniform_edges(int n) {
  std::vector<double> e;
  for (int b = 0; b <= n; ++b) e.push_back(360.0 + 470.0 * b / n);
  return e;
}

// The channel index of each bucket, in wavelength order, and check the names are the centres.
std::vector<int> bucket_channels(const Image& img, const std::vector<double>& edges) {
  std::vector<int> out;
  for (size_t b = 0; b + 1 < edges.size(); ++b) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "S0.%.6fnm", 0.5 * (edges[b] + edges[b + 1]));
    std::string name = buf;
    name[name.rfind('.')] = ',';
    int c = img.channel_index(name);
    INFO("bucket channel " << name);
    REQUIRE(c >= 0);
    out.push_back(c);
  }
  return out;
}

json emitter_scene(double kelvin, int buckets) {
  return {
      {"film", {{"resolution", {64, 64}}, {"type", "spectral"}, {"buckets", buckets}}},
      {"camera", {{"type", "pinhole"}, {"fov", 30}, {"look_at", {{"eye", {0, 0, 2}}, {"target", {0, 0, 0}}}}}},
      {"objects", {{{"name", "lamp"},
                    {"shape", {{"type", "quad"}, {"corner", {-5, -5, 0}}, {"edge1", {10, 0, 0}}, {"edge2", {0, 10, 0}}}},
                    {"emission", {{"radiance", {{"blackbody", kelvin}}}, {"two_sided", true}}}}}},
  };
}

}  // namespace

TEST_CASE("spectral film: the bucket estimator is the bucket mean, also with terminated secondaries", "[film]") {
  // Deterministic: the wavelength sample u on a fine grid (N points), so the estimator's mean over
  // the grid is a Riemann sum of its expectation. Each λᵢ moves by at most 1/(N p_min) ≈ 0.015 nm
  // between grid points, so a bucket's count is off by about one point at each edge: relative
  // error ~ 2 · 0.015 nm / 29 nm ≈ 1e-3 at the dim ends, far less in the middle. Tolerance 2e-3.
  json film_json = {{"type", "spectral"}, {"buckets", 16}};
  Params p(film_json, "test.json", "film");
  FilmSettings settings;
  auto film = make_film(p, settings);
  auto spectrum = make_blackbody(4000.f);
  const auto edges = uniform_edges(16);
  const int N = 1 << 16;
  for (bool terminate : {false, true}) {
    auto acc = film->make_accumulator(N, 0);
    acc->reset();
    for (int k = 0; k < N; ++k) {
      SampledWavelengths w = SampledWavelengths::sample_visible((k + 0.5f) / N);
      SampledSpectrum L = spectrum->sample(w);
      if (terminate) {  // as a dispersive refraction leaves it: the secondaries' values are moot
        w.terminate_secondary();
        for (int i = 1; i < kNumWavelengths; ++i) L[i] = 1e30f;
      }
      acc->add(L, w, 1.f);
    }
    Image img(1, 1, film->beauty_channels());
    film->write_pixel(0, 0, *acc, img);
    auto ch = bucket_channels(img, edges);
    for (int b = 0; b < 16; ++b) {
      double expect = integrate([&](double l) { return spectrum->value(float(l)); }, edges[b], edges[b + 1]) /
                      (edges[b + 1] - edges[b]);
      INFO("terminate " << terminate << " bucket " << b << ": " << img.at(0, 0, ch[b]) << " vs " << expect);
      CHECK(img.at(0, 0, ch[b]) == Approx(expect).epsilon(2e-3));
    }
  }
}

TEST_CASE("spectral film: a blackbody emitter seen directly gives Planck's law in the buckets", "[film]") {
  // 2500 K over 360-830 nm rises all the way (Wien peak 1159 nm), 7.5 % from one 29.4 nm bucket to
  // the next at the red end and 2.4x at the blue end: a bucket off by one fails as surely as a
  // missing pdf (a factor 0.5-1.9 across the range), bucket width (29.4) or 1/4.
  const double K = 2500;
  const int nb = 16;
  auto s = scene_from(emitter_scene(K, nb));
  Image img = render_scene(*s, 256);
  const auto edges = uniform_edges(nb);
  auto ch = bucket_channels(img, edges);

  // Planck's law as Sweep normalises it: luminance Y = 1 on the 1 nm CIE grid (renderer/spectrum.cpp).
  double y = 0, ybar = cie_y_integral();
  for (int i = 0; i <= 470; ++i) y += blackbody(360 + i, K) * cie_y(360.f + i) * ((i == 0 || i == 470) ? 0.5 : 1.0);
  const double norm = ybar / y;
  std::vector<double> expect(nb);
  for (int b = 0; b < nb; ++b)
    expect[b] = norm * integrate([&](double l) { return blackbody(l, K); }, edges[b], edges[b + 1]) / (edges[b + 1] - edges[b]);

  // Per-bucket mean over the 4096 pixels and its standard error from the pixel-to-pixel spread
  // (pixels are scrambled independently). The dim red end sets the spp: its last bucket holds
  // 0.8 % of the wavelength density, about half a stratum of a 64-sample pixel, so the count of
  // wavelengths landing in it is close to Poisson (measured: 1.5 % standard error at 32², 64 spp,
  // too coarse to see a one-bucket shift); at 64² and 256 spp it is at most 0.13 %.
  const int P = img.width * img.height;
  double worst_rel_se = 0, smallest_step = 1e9;
  for (int b = 0; b < nb; ++b) {
    double sum = 0, sum2 = 0;
    for (int yy = 0; yy < img.height; ++yy)
      for (int x = 0; x < img.width; ++x) {
        double v = img.at(x, yy, ch[b]);
        sum += v;
        sum2 += v * v;
      }
    double mean = sum / P, var = std::max(0.0, sum2 / P - mean * mean) * P / (P - 1);
    double se = std::sqrt(var / P);
    worst_rel_se = std::max(worst_rel_se, se / expect[b]);
    if (b + 1 < nb) smallest_step = std::min(smallest_step, std::abs(expect[b + 1] / expect[b] - 1));
    INFO("bucket " << b << " (" << edges[b] << "-" << edges[b + 1] << " nm): " << mean << " vs Planck " << expect[b]
                   << ", standard error " << se << " (" << se / expect[b] * 100 << " %)");
    // 4 standard errors, plus 2e-4 relative: Sweep interpolates Planck's law linearly from a 1 nm
    // table, which overestimates a convex curve's bucket mean by about f''/(12 f) nm², 1e-4 at 360 nm.
    CHECK(std::abs(mean - expect[b]) <= 4 * se + 2e-4 * expect[b]);
  }
  // The test's power: 4 standard errors are well inside the smallest step between neighbours.
  INFO("worst relative standard error " << worst_rel_se << ", smallest neighbour step " << smallest_step);
  CHECK(4 * worst_rel_se < 0.25 * smallest_step);
}

namespace {

// The default Cornell room (RGB walls, blackbody light, dispersive glass, gold) at 32², with
// the film set by `sets`.
std::unique_ptr<Scene> cornell(std::vector<std::string> sets) {
  sets.push_back("film.resolution=[32,32]");
  return load_scene(std::string(SWEEP_SOURCE_DIR) + "/scenes/cornell.json", sets);
}

}  // namespace

TEST_CASE("spectral film: R, G, B are the rgb film's, bit for bit, and any thread count gives the same image", "[film]") {
  Image rgb = render_scene(*cornell({}), 8, 2);
  auto spectral_scene = cornell({"film.type=spectral", "film.buckets=8"});
  Image spec = render_scene(*spectral_scene, 8, 2);
  REQUIRE(spec.nchannels() == 3 + 8);
  int mismatches = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) mismatches += rgb.at(x, y, c) != spec.at(x, y, c);
  CHECK(mismatches == 0);
  Image one = render_scene(*spectral_scene, 8, 1);
  CHECK(one.data == spec.data);
}

TEST_CASE("spectral film: the buckets integrated against the CIE curves give the film's R, G, B", "[film]") {
  // Both sides are estimated from the same samples of the same render (the default Cornell room:
  // RGB walls, a 5000 K light, dispersive glass whose refractions terminate the secondary
  // wavelengths, gold). They differ by the bucket quantisation: in the buckets a sample's x̄(λ) is
  // replaced by the bucket's mean x̄̄_b, which (a) biases the result by Σ_b ∫_b L (x̄̄_b − x̄) dλ / ∫ȳ
  // and (b) adds that difference's own noise. 470 buckets of 1 nm (each one linear piece of
  // the linearly interpolated 1 nm CIE table, so ∫_b x̄ is exact): (a) is computed below for the light's
  // spectrum, (b) measured from the pixels. At 16 buckets (b) is 20x larger: a pixel's R, G, B from
  // its buckets is then 4.5 % of its luminance off (median; 94 buckets 0.9 %, 470 buckets 0.19 %).
  const int nb = 470;
  const auto edges = uniform_edges(nb);
  std::vector<std::array<double, 3>> cmf(nb);  // ∫_b x̄, ȳ, z̄ dλ / ∫ȳ
  for (int b = 0; b < nb; ++b) {
    cmf[b][0] = integrate([](double l) { return cie_x(float(l)); }, edges[b], edges[b + 1]) / cie_y_integral();
    cmf[b][1] = integrate([](double l) { return cie_y(float(l)); }, edges[b], edges[b + 1]) / cie_y_integral();
    cmf[b][2] = integrate([](double l) { return cie_z(float(l)); }, edges[b], edges[b + 1]) / cie_y_integral();
  }
  // (a) for the light's 5000 K blackbody, exact integrals both ways.
  double bias = 0;
  {
    auto bb = make_blackbody(5000.f);
    double exact[3] = {0, 0, 0}, bucketed[3] = {0, 0, 0};
    for (int b = 0; b < nb; ++b) {
      auto f = [&](double l) { return double(bb->value(float(l))); };
      double mean = integrate(f, edges[b], edges[b + 1]) / (edges[b + 1] - edges[b]);
      exact[0] += integrate([&](double l) { return f(l) * cie_x(float(l)); }, edges[b], edges[b + 1]);
      exact[1] += integrate([&](double l) { return f(l) * cie_y(float(l)); }, edges[b], edges[b + 1]);
      exact[2] += integrate([&](double l) { return f(l) * cie_z(float(l)); }, edges[b], edges[b + 1]);
      for (int c = 0; c < 3; ++c) bucketed[c] += mean * cmf[b][c];
    }
    for (int c = 0; c < 3; ++c) bias = std::max(bias, std::abs(bucketed[c] / (exact[c] / cie_y_integral()) - 1));
    INFO("relative quantisation bias of X, Y, Z for a 5000 K blackbody in 1 nm buckets: at most " << bias);
    CHECK(bias < 1e-5);
  }

  auto s = cornell({"film.type=spectral", "film.buckets=" + std::to_string(nb)});
  Image img = render_scene(*s, 64);
  auto ch = bucket_channels(img, edges);
  const int P = img.width * img.height;
  double sum_rgb[3] = {0, 0, 0}, sum_d[3] = {0, 0, 0}, sum_d2[3] = {0, 0, 0};
  std::vector<double> per_pixel;  // the largest channel difference relative to the pixel's luminance
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double X = 0, Y = 0, Z = 0;
      for (int b = 0; b < nb; ++b) {
        double v = img.at(x, y, ch[b]);
        X += v * cmf[b][0];
        Y += v * cmf[b][1];
        Z += v * cmf[b][2];
      }
      Vec3 rgb = xyz_to_rgb(s->film.color_space, {float(X), float(Y), float(Z)});
      const double from[3] = {rgb.x, rgb.y, rgb.z};
      double worst = 0;
      for (int c = 0; c < 3; ++c) {
        double d = from[c] - img.at(x, y, c);
        sum_rgb[c] += img.at(x, y, c);
        sum_d[c] += d;
        sum_d2[c] += d * d;
        worst = std::max(worst, std::abs(d) / std::max(luminance(img, x, y), 1e-3));
      }
      per_pixel.push_back(worst);
    }
  for (int c = 0; c < 3; ++c) {
    double mean_d = sum_d[c] / P, se = std::sqrt(std::max(0.0, sum_d2[c] / P - mean_d * mean_d) / (P - 1));
    double mean = sum_rgb[c] / P;
    INFO("channel " << c << ": image mean " << mean << ", from the buckets minus the film " << mean_d << " ("
                    << mean_d / mean << " relative), standard error " << se);
    // 5 standard errors (pixels share the sampler's per-render permutations, so the spread-based
    // error may be a little optimistic) plus the bias (a), with 10x room for the scene's other spectra.
    CHECK(std::abs(mean_d) <= 5 * se + 10 * bias * mean);
  }
  // Per pixel the difference is noise (b), heavy-tailed where a few dispersed samples dominate a
  // pixel; at 64 spp measured: median 0.19-0.20 %, 99th percentile 1.2 %, largest 3.1 % (padded
  // camera dimensions) and 6.7 % (the joint camera net: another draw of the same heavy tail) of the
  // pixel's luminance. The median and 99th percentile have 2x room; the single largest pixel is one
  // draw of the tail, bounded at 12 %. A swapped or mis-scaled bucket is off by far more.
  std::sort(per_pixel.begin(), per_pixel.end());
  INFO("per-pixel difference relative to luminance: median " << per_pixel[P / 2] << ", 99th percentile "
                                                             << per_pixel[P * 99 / 100] << ", largest " << per_pixel.back());
  CHECK(per_pixel[P / 2] < 0.004);
  CHECK(per_pixel[P * 99 / 100] < 0.025);
  CHECK(per_pixel.back() < 0.12);
}
