// `sweep psf --bokeh SPEC --A 100 --w 1 --T 1 --s 0.5 --m 50,0 --size 257[xH] [--supersample K]
//  [--time-steps N] -o psf.exr`: writes the analytic focus-sweep PSF (camera/focus_sweep_psf.h) as a
// unit-sum single-channel EXR whose header records every parameter. Bad input: one line, exit 2,
// no file written.
#include <iostream>

#include "renderer/base/bokeh.h"
#include "renderer/text_numbers.h"
#include "camera/psf_from_scene.h"
#include "cli/command.h"
#include "renderer/error.h"
#include "renderer/scene.h"

namespace sweep {
namespace {

struct Opts {
  std::string bokeh = "disc", A = "100", w = "1", T = "1", s = "0", m = "0,0", size = "257", supersample = "4",
              time_steps = "0", out;
  std::string scene, object;
  std::vector<std::string> sets;
};

// --from-scene: camera/psf_from_scene.h (the library computes it; this only parses flags).
void fill_from_scene(const Opts& o, PsfParams& p) {
  auto scene = load_scene(o.scene, o.sets);
  // No --object: the centre PSF (s = 0, m = 0), the one a focus-sweep deconvolution uses.
  p = psf_params_from_scene(*scene, o.object.empty() ? std::nullopt : std::optional(o.object));
}

CommandRegistration reg("psf", "Analytic focus-sweep PSF of a bokeh (paper Eq. 15) as a unit-sum EXR",
                        [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("--bokeh", o->bokeh, "disc | bowl | clipped_bowl[:ALPHA] | polygon:N | image:FILE");
  app.add_option("--A", o->A, "Bokeh diameter per unit slope (pixels)");
  app.add_option("--w", o->w, "Focus sweep speed (slope per second)");
  app.add_option("--T", o->T, "Exposure time (seconds)");
  app.add_option("--s", o->s, "Object slope (depth offset)");
  app.add_option("--m", o->m, "Object velocity X,Y (pixels per second; y down the rows)");
  app.add_option("--size", o->size, "Grid size N or WxH (pixels)");
  app.add_option("--supersample", o->supersample, "Point samples per pixel side for non-radial bokehs");
  app.add_option("--time-steps", o->time_steps, "Time steps (0: automatic)");
  app.add_option("-o,--output", o->out, "Output EXR")->required();
  auto* from = app.add_option("--from-scene", o->scene, "Take A, w, T, the bokeh, s and m from a scene's camera and object");
  app.add_option("--object", o->object, "The object of --from-scene (default: the centre PSF, s = 0, m = 0)")->needs(from);
  app.add_option("--set", o->sets, "Override a value of the --from-scene scene by its JSON path")->take_all()->needs(from);
  for (const char* flag : {"--bokeh", "--A", "--w", "--T", "--s", "--m"}) from->excludes(app.get_option(flag));
  return [o]() {
    require_output_file(o->out, "--output", {".exr"});
    PsfParams p;
    if (!o->scene.empty()) {
      fill_from_scene(*o, p);
    } else {
      p.bokeh_spec = o->bokeh;
      p.bokeh = make_bokeh_from_spec(o->bokeh);
      p.A = parse_finite("--A", o->A);
      p.w = parse_finite("--w", o->w);
      p.T = parse_finite("--T", o->T);
      p.s = parse_finite("--s", o->s);
      p.m = parse_vec2("--m", o->m);
    }
    std::tie(p.width, p.height) = parse_size("--size", o->size);
    p.supersample = parse_int("--supersample", o->supersample);
    p.time_steps = parse_int("--time-steps", o->time_steps);
    validate(p);
    Image img = render_psf(p);
    write_exr(o->out, img);
    std::cerr << "psf: " << o->out << " (" << p.width << "x" << p.height << ", "
              << img.metadata["sweep:psf.time_steps"] << " time nodes (two a step), captured fraction "
              << img.metadata["sweep:psf.captured_fraction"] << ")\n";
    return kExitOk;
  };
});

}  // namespace
}  // namespace sweep
