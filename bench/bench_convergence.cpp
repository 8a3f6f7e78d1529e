// Benchmark "convergence" (issue #17): Monte Carlo noise of the camera integral against the sample
// count on scenes/textured_plane.json (a natural image on a diffuse plane at s = 0 moving 30 px/s,
// the paper's camera, 384² film), for the focus sweep with the bowl and the disc bokeh and for a
// thin lens focused 0.5 D beyond the plane (a 50 px defocus disc). Noise is the RMS over pixels
// and sRGB channels of the difference of two seeds' renders over √2, in [0, 1] units: the
// per-pixel standard deviation of one render, without needing a converged reference. The rate is
// the least-squares slope of log noise against log spp over 64 spp and up; the CPU-seconds to
// reach σ = 1e-3 (the paper's sensor noise) extrapolate that fit and price each sample at the
// largest count's measured CPU time per sample. --quick: a 96² crop of the same camera (same pixel
// pitch) at 16-256 spp, a smoke run for the test suite.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "renderer/error.h"
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "renderer/install_paths.h"
#include "renderer/render.h"

namespace sweep {
namespace {

struct CameraCase {
  const char* name;
  std::vector<std::string> sets;
};

// RMS of (a − b)/√2 over every pixel of channel c (0-2), or of all three (c = 3).
double seed_noise(const Image& a, const Image& b, int c) {
  double sum = 0;
  size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int k = 0; k < 3; ++k)
        if (c == 3 || k == c) sum += sqr(double(a.at(x, y, k)) - double(b.at(x, y, k))), ++n;
  return std::sqrt(sum / double(n) / 2);
}

json run(const BenchOptions& o) {
  const std::string file = data_file("scenes/textured_plane.json");
  std::vector<int> spps = o.quick ? std::vector<int>{16, 64, 256} : std::vector<int>{16, 64, 256, 1024, 4096};
  std::vector<std::string> size_sets;
  if (o.quick) size_sets = {"film.resolution=[96,96]", "camera.sensor_width=0.00096"};
  const std::vector<CameraCase> cases = {
      {"bowl", {"camera.bokeh.type=bowl"}},
      {"disc", {"camera.bokeh.type=disc"}},
      // The same two without aimed lens-time sampling (camera/lens_time_aim.h): what it gains.
      {"bowl_unaimed", {"camera.bokeh.type=bowl", "camera.aimed_sampling=false"}},
      {"disc_unaimed", {"camera.bokeh.type=disc", "camera.aimed_sampling=false"}},
      {"thin_lens",
       {"camera.type=thin_lens", "camera.focus_near=null", "camera.focus_far=null", "camera.sweep=null",
        "camera.magnification=null", "camera.focus_distance=1", "camera.bokeh.type=disc", "objects[0].placement.s=0.5"}},
  };
  const std::vector<std::string>& wanted = o.cases;
  for (const std::string& w : wanted)
    if (std::none_of(cases.begin(), cases.end(), [&](const CameraCase& c) { return w == c.name; }))
      throw InputError("--cases: unknown case \"" + w + "\" (bowl, disc, bowl_unaimed, disc_unaimed, thin_lens)");
  const double full_pixels = 384.0 * 384.0;
  json out;
  out["scene"] = "scenes/textured_plane.json" + std::string(o.quick ? " (96x96 crop)" : " 384x384");
  out["noise_definition"] = "RMS over pixels and sRGB channels of (seed 1 - seed 2)/sqrt(2)";
  for (const CameraCase& cc : cases) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), cc.name) == wanted.end()) continue;
    std::vector<std::string> sets = size_sets;
    sets.insert(sets.end(), cc.sets.begin(), cc.sets.end());
    auto scene = load_scene(file, sets);
    const double pixels = double(scene->film.width) * scene->film.height;
    json rows = json::array();
    std::vector<double> lx, ly;
    double cpu_per_sample = 0;
    for (int spp : spps) {
      RenderOptions ro;
      ro.spp = spp;
      ro.threads = o.threads;
      ro.seed = 1;
      RenderResult a = render(*scene, ro);
      ro.seed = 2;
      RenderResult b = render(*scene, ro);
      const double noise = seed_noise(a.image, b.image, 3), cpu = 0.5 * (a.cpu_seconds + b.cpu_seconds);
      cpu_per_sample = cpu / (pixels * spp);
      const double rays = double(a.stats.rays + a.stats.shadow_rays) / double(a.samples);
      const double nr = seed_noise(a.image, b.image, 0), ng = seed_noise(a.image, b.image, 1), nb = seed_noise(a.image, b.image, 2);
      rows.push_back({{"spp", spp}, {"noise", noise}, {"noise_rgb", {nr, ng, nb}}, {"cpu_seconds", cpu}, {"rays_per_sample", rays}});
      std::fprintf(stderr, "  %-9s %5d spp  noise %.3e (R %.2e G %.2e B %.2e)  %.1f CPU-s  %.2f rays/sample\n", cc.name, spp, noise, nr, ng, nb,
                   cpu, rays);
      if (spp >= 64) {
        lx.push_back(std::log(double(spp)));
        ly.push_back(std::log(noise));
      }
    }
    // Least-squares line through (log spp, log noise).
    const double n = double(lx.size());
    double mx = 0, my = 0;
    for (size_t i = 0; i < lx.size(); ++i) mx += lx[i] / n, my += ly[i] / n;
    double sxx = 0, sxy = 0;
    for (size_t i = 0; i < lx.size(); ++i) sxx += sqr(lx[i] - mx), sxy += (lx[i] - mx) * (ly[i] - my);
    const double slope = sxy / sxx, rate = -slope;
    const double spp_to_target = std::exp((std::log(1e-3) - (my - slope * mx)) / slope);
    json r;
    r["rows"] = rows;
    r["fitted_rate"] = rate;
    r["fit_range_spp"] = {spps[spps.size() - lx.size()], spps.back()};
    r["spp_to_1e-3"] = spp_to_target;
    r["cpu_seconds_to_1e-3_384x384"] = spp_to_target * cpu_per_sample * full_pixels;
    std::fprintf(stderr, "  %-9s rate N^-%.3f, 1e-3 at %.0f spp: %.0f CPU-s for the 384^2 frame\n", cc.name, rate, spp_to_target,
                 spp_to_target * cpu_per_sample * full_pixels);
    out[cc.name] = r;
  }
  return out;
}

BenchRegistration reg("convergence", "Camera-integral noise vs spp on the textured plane (bowl, disc, thin lens); rate and CPU-s to 1e-3", run);

}  // namespace
}  // namespace sweep
