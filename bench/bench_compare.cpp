// Benchmark "compare" (issue #11): what the ray-traced camera comparison costs and how clean its
// renders are. Runs the study (study/compare.h) on scenes/fish/fish.json at the scene's spp and
// at a quarter of it, into a temporary folder, and prints per camera the CPU-seconds of its
// render, the Monte Carlo noise reached (RMS over pixels and sRGB channels of the mean of the two
// seeds' renders, exposure-normalised: study/compare.h), the convergence rate between the two counts and the spp
// that rate needs for the paper's sensor noise 1e-3. --quick: a 128² crop around the yellow fish
// at 32 and 8 spp, a smoke run for the test suite.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "renderer/install_paths.h"
#include "renderer/scene.h"
#include "study/compare.h"

namespace sweep {
namespace {

json run(const BenchOptions& o) {
  const std::string file = data_file("scenes/fish/fish.json");
  std::vector<std::string> sets;
  if (o.quick)  // 128² of the same pixel pitch, the yellow fish's raster moved into it
    sets = {"film.resolution=[128,128]", "camera.sensor_width=0.00128", "objects[1].placement.raster=[64,64]"};
  auto scene = load_scene(file, sets);
  const int spp = o.quick ? 32 : scene->spp;
  char tmpl[] = "/tmp/sweep-bench-compare-XXXXXX";
  if (!mkdtemp(tmpl)) throw std::runtime_error("cannot create a temporary folder");
  const std::string dir = tmpl;
  json out;
  out["scene"] = "scenes/fish/fish.json" + std::string(o.quick ? " (128x128 crop)" : "");
  out["film"] = {scene->film.width, scene->film.height};
  study::CompareOptions opts;
  opts.cameras = {"normal", "disc", "bowl", "clipped_bowl"};
  opts.threads = o.threads;
  opts.psf_check = false;
  opts.contact_sheet = false;
  opts.crop = o.quick ? 8 : 16;
  json runs = json::object();
  for (int n : {spp / 4, spp}) {
    opts.spp = n;
    runs[std::to_string(n)] = study::run_compare(file, sets, dir + "/spp" + std::to_string(n), opts).summary;
  }
  std::filesystem::remove_all(dir);
  const json& lo = runs[std::to_string(spp / 4)];
  const json& hi = runs[std::to_string(spp)];
  for (const auto& cam : opts.cameras) {
    const json& a = lo["cameras"][cam];
    const json& b = hi["cameras"][cam];
    const double n0 = a["mc_noise_normalised"], n1 = b["mc_noise_normalised"], cpu = b["cpu_seconds"]["render"];
    const double rate = std::log(n0 / n1) / std::log(4.0);
    const double spp_target = spp * std::pow(n1 / 1e-3, 1 / rate);
    const double psnr = b["scores"]["frame"]["psnr"];
    out[cam] = {{"spp", spp},         {"cpu_seconds", cpu},         {"mc_noise", n1}, {"mc_noise_quarter_spp", n0},
                {"rate", rate},       {"spp_to_1e-3", spp_target},  {"cpu_seconds_to_1e-3", cpu * spp_target / spp},
                {"frame_psnr", psnr}};
    std::fprintf(stderr, "  %-13s %5d spp  %7.1f CPU-s  MC noise %.2e (%.2e at %d spp, rate N^-%.2f)  1e-3 at %.0f spp, %.0f CPU-s  frame %.2f dB\n",
                 cam.c_str(), spp, cpu, n1, n0, spp / 4, rate, spp_target, cpu * spp_target / spp, psnr);
  }
  out["ground_truth"] = hi["ground_truth"];
  return out;
}

BenchRegistration reg("compare", "The fish comparison: CPU-s per camera, MC noise reached and spp to 1e-3", run);

}  // namespace
}  // namespace sweep
