// `sweep compare SCENE -o OUTDIR [--cameras normal,disc,bowl,clipped_bowl] [--spp N] [--seed S]
//  [--noise-sigma 1e-3] [--poisson PHOTONS] [--noise-seed S] [--focus-object NAME] [--register]
//  [--crop PX] [--no-psf-check] [--psf-check-spp N] [--threads K] [--set PATH=VALUE ...] [--quiet]`
// The paper's camera comparison, ray traced (study/compare.h, docs/compare.md): renders the scene
// with each camera and a pinhole ground truth, deconvolves, and writes OUTDIR/metrics.csv,
// summary.json, the images as EXR and contact.png. One progress line per stage on stderr.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/command.h"
#include "renderer/error.h"
#include "renderer/text_numbers.h"
#include "study/compare.h"

namespace sweep {
namespace {

struct Opts {
  std::string scene, outdir, cameras = "normal,disc,bowl,clipped_bowl", focus_object, poisson;
  int spp = 0, threads = 0, crop = 16, psf_check_spp = 1024;
  long long seed = -1, noise_seed = 1;
  double noise_sigma = 1e-3;
  std::vector<std::string> sets;
  bool quiet = false, do_register = false, no_psf_check = false;
};

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int run(const Opts& o) {
  study::CompareOptions c;
  c.cameras = split_names(o.cameras);
  c.spp = o.spp;
  if (o.seed >= 0) c.seed = uint64_t(o.seed);
  c.noise_sigma = o.noise_sigma;
  if (!std::isfinite(o.noise_sigma) || o.noise_sigma < 0)
    throw InputError("--noise-sigma: expected a finite number >= 0, got " + std::to_string(o.noise_sigma));
  if (!o.poisson.empty()) c.poisson_photons = parse_finite("--poisson", o.poisson);
  c.noise_seed = uint64_t(o.noise_seed);
  if (!o.focus_object.empty()) c.focus_object = o.focus_object;
  c.register_shifts = o.do_register;
  c.crop = o.crop;
  c.threads = o.threads;
  c.psf_check = !o.no_psf_check;
  c.psf_check_spp = o.psf_check_spp;
  if (!o.quiet) c.progress = [](const std::string& line) { std::fprintf(stderr, "compare: %s\n", line.c_str()); };
  study::CompareResult r = study::run_compare(o.scene, o.sets, o.outdir, c);
  if (!o.quiet) {
    std::printf("%-14s %-14s %8s %7s\n", "camera", "region", "psnr", "ssim");
    for (auto& row : r.rows) std::printf("%-14s %-14s %8.2f %7.4f\n", row.camera.c_str(), row.region.c_str(), row.psnr, row.ssim);
    std::printf("wrote %s/metrics.csv, summary.json, contact.png and the images\n", o.outdir.c_str());
  }
  return kExitOk;
}

CommandRegistration reg("compare", "Render, deconvolve and score normal, disc, bowl and clipped-bowl cameras on one scene", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("scene", o->scene, "Scene file with a focus_sweep camera")->required();
  app.add_option("-o,--output", o->outdir, "Output folder (created; finished renders in it are reused)")->required();
  app.add_option("--cameras", o->cameras, "Comma-separated: normal (static thin lens) and bokeh names")->capture_default_str();
  app.add_option("--spp", o->spp, "Samples per pixel, even (two seeds of spp/2)")->check(in_range(2, 1 << 30))->default_str("scene");
  app.add_option("--seed", o->seed, "Sampler seed (the second half uses seed + 1)")->check(in_range(0, kMaxSeed - 1))->default_str("scene");
  app.add_option("--noise-sigma", o->noise_sigma, "Gaussian sensor noise std, [0,1] units")->capture_default_str();
  app.add_option("--poisson", o->poisson, "Shot noise: photons at pixel value 1")->type_name("PHOTONS")->default_str("none");
  app.add_option("--noise-seed", o->noise_seed, "Seed of the sensor noise")->check(in_range(0, kMaxSeed))->capture_default_str();
  app.add_option("--focus-object", o->focus_object, "Object the normal camera focuses on")->default_str("sweep centre");
  app.add_flag("--register", o->do_register, "Score each region after aligning it to the truth by the shift that minimises its MSE (reports the shift removed)");
  app.add_option("--crop", o->crop, "Border pixels left out of every score")->check(in_range(0, 1 << 20))->capture_default_str();
  app.add_flag("--no-psf-check", o->no_psf_check, "Skip the rendered point-source check of each PSF");
  app.add_option("--psf-check-spp", o->psf_check_spp, "Samples per pixel of the point-source check")->check(in_range(2, 1 << 30))->capture_default_str();
  app.add_option("--threads", o->threads, "Worker threads (0 or absent: all cores)")->check(in_range(0, kMaxThreads));
  app.add_option("--set", o->sets, "Override a scene value by its JSON path")->take_all();
  app.add_flag("--quiet", o->quiet, "No progress or table output");
  return [o]() { return run(*o); };
});

}  // namespace
}  // namespace sweep
