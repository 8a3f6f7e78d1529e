// `sweep render SCENE.json|SCENE.pbrt -o OUT.exr [--spp N] [--seed S] [--threads K] [--set PATH=VALUE ...]
//  [--quiet] [--preview PNG | --no-preview] [--preview-exposure EV] [--pbrt-colors]`
// Renders a scene to EXR (written to a temporary name, renamed when complete) and, unless told not
// to, an sRGB PNG preview beside it (OUT.png).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "cli/progress.h"
#include "renderer/api.h"
#include "renderer/base/integrator.h"
#include "renderer/pbrt/translate.h"
#include "renderer/text_numbers.h"

namespace sweep {
namespace {

struct Opts {
  std::string scene, output, preview;
  int spp = 0, threads = 0;
  long long seed = -1;
  std::vector<std::string> sets;
  bool quiet = false, no_preview = false, pbrt_colors = false;
  std::string preview_exposure = "0";  // stops, or "auto"
};

void check_output_path(const std::string& out) {
  require_output_file(out, "--output", {".exr"});
}

// The preview is checked with the EXR, before the render, so that a bad --preview cannot fail
// after the EXR is written.
void check_preview(const Opts& o) {
  if (o.preview_exposure != "auto" && std::abs(parse_finite("--preview-exposure", o.preview_exposure)) > 64)
    throw InputError("--preview-exposure: expected a finite number of stops in [-64, 64], or auto");
  if (o.no_preview || o.preview.empty()) return;
  require_output_file(o.preview, "--preview", {".png", ".jpg", ".jpeg"});
}

int run(const Opts& o) {
  check_output_path(o.output);
  check_preview(o);
  // A JPEG preview is OpenImageIO's: its module is mapped before the render allocates (a PNG is
  // encoded by the core).
  if (!o.no_preview && !o.preview.empty() && !is_png_path(o.preview)) load_image_module();
  if (o.pbrt_colors && !pbrt::is_pbrt_path(o.scene)) throw InputError("--pbrt-colors: only for a .pbrt scene");
  auto scene = load_scene(o.scene, o.sets, o.pbrt_colors);
  RenderOptions ro;
  ro.spp = o.spp;
  ro.threads = o.threads;
  if (o.seed >= 0) ro.seed = uint64_t(o.seed);
  Progress progress("render", o.quiet);
  ro.progress = [&](double f) { progress.update(f); };
  RenderResult r = render_image(*scene, ro);
  progress.finish();
  WriteOptions wo;
  wo.pixel_type = scene->film.half ? PixelType::Half : PixelType::Float;
  wo.auto_exposure = o.preview_exposure == "auto";
  if (!wo.auto_exposure) wo.preview_exposure = float(parse_finite("--preview-exposure", o.preview_exposure));
  std::string preview;
  if (!o.no_preview && scene->integrator->has_beauty()) {
    preview = o.preview.empty() ? std::filesystem::path(o.output).replace_extension(".png").string() : o.preview;
    wo.preview = preview;
  }
  write_render(o.output, r.image, wo);
  if (wo.pixel_type == PixelType::Half)
    if (std::string w = half_overflow_warning(o.output, r.image); !w.empty())
      std::fprintf(stderr, "sweep: warning: %s (film.pixel_type float keeps them)\n", w.c_str());
  if (!o.quiet) {
    std::printf("wrote %s%s%s: %dx%d, %d spp, %.2fs (%.0f camera samples/s, %.0f rays/s)\n", o.output.c_str(),
                preview.empty() ? "" : " and ", preview.c_str(), scene->film.width, scene->film.height, r.spp, r.seconds,
                double(r.samples) / r.seconds, double(r.stats.rays + r.stats.shadow_rays) / r.seconds);
  }
  if (r.nonfinite_samples)
    std::fprintf(stderr, "sweep: warning: %llu non-finite samples were dropped\n", (unsigned long long)r.nonfinite_samples);
  return kExitOk;
}

CommandRegistration reg("render", "Render a scene file to EXR (and a PNG preview)", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("scene", o->scene, "Scene file (JSON, or pbrt-v4 .pbrt imported in memory)")->required();
  app.add_option("-o,--output", o->output, "Output EXR")->required();
  app.add_option("--spp", o->spp, "Samples per pixel (overrides the scene)")->check(in_range(1, 1 << 30))->default_str("scene");
  app.add_option("--seed", o->seed, "Sampler seed (overrides the scene)")->check(in_range(0, kMaxSeed))->default_str("scene");
  app.add_option("--threads", o->threads, "Worker threads (0 or absent: all cores)")->check(in_range(0, kMaxThreads));
  app.add_option("--set", o->sets, "Override a scene value by its JSON path, e.g. camera.fov=30")->take_all();
  app.add_flag("--quiet", o->quiet, "No progress or summary output");
  auto* preview = app.add_option("--preview", o->preview, "PNG preview path")->default_str("OUT.png");
  // The two contradict each other: asking for both is refused rather than one silently winning.
  app.add_flag("--no-preview", o->no_preview, "Do not write a PNG preview")->excludes(preview);
  app.add_flag("--pbrt-colors", o->pbrt_colors, "For a .pbrt scene: pbrt-v4's RGB upsampling (its interpolated table) instead of Sweep's exact fit");
  app.add_option("--preview-exposure", o->preview_exposure, "Preview exposure in stops, or auto (the 99th percentile of the lit pixels maps to 1)")->type_name("EV|auto");
  return [o]() { return run(*o); };
});

}  // namespace
}  // namespace sweep
