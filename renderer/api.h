// The library's entry point: what `sweep render` does, as three calls that any program (the CLI,
// the comparison study, the dataset generator, the Python module) makes the same way:
//
//   auto scene = sweep::load_scene("scene.json", {"camera.bokeh.type=bowl"});   // or a json value
//   sweep::RenderResult r = sweep::render_image(*scene, {.spp = 64});
//   sweep::write_render("out.exr", r.image, {.preview = "out.png"});
//
// load_scene validates everything (errors are InputError, one line naming the file and JSON path);
// render_image fills r.image with all channels (R, G, B and any AOVs) and every header attribute
// (render_metadata below); write_render writes the EXR and its PNG preview as one transaction.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "renderer/render.h"
#include "renderer/scene.h"

namespace sweep {

// A scene from a JSON value, with `--set`-style overrides applied first. `file_for_messages` names
// it in errors and is the folder relative paths (textures, meshes) resolve against ("" = cwd).
std::unique_ptr<Scene> load_scene_json(json j, const std::string& file_for_messages,
                                       const std::vector<std::string>& overrides);

// Renders and attaches the header metadata to the image.
RenderResult render_image(const Scene& scene, const RenderOptions& opts);

// The EXR header attributes of a render: scene hash, spp, seed, camera, integrator, colour space,
// the paper's dictionary (sweep:paper.*), the resolved scene (sweep:scene) and per-object labels
// (sweep:objects: name, labels, depth and, for lens cameras, s and m).
json render_metadata(const Scene& scene, const RenderResult& r);
// The per-object labels alone (the value of sweep:objects).
json object_labels(const Scene& scene);

// One line per object that lies outside the focus sweep's ranges, |s| > S/2 or |m| > M/2 with
// M = A·w (the paper's Sec. 3): there the PSF is no longer invariant, so one deconvolution does not
// fit it. Empty for cameras without a sweep.
std::vector<std::string> sweep_range_warnings(const Scene& scene);

struct WriteOptions {
  std::optional<std::string> preview;  // PNG (or JPEG) path; unset: no preview
  float preview_exposure = 0;          // stops
  bool auto_exposure = false;          // choose preview_exposure by auto_preview_exposure()
  PixelType pixel_type = PixelType::Float;
};
// The EXR, and the preview if asked for, as one transaction: both are written to temporary names
// first and renamed only when both are complete, so a failure leaves the previous pair intact.
void write_render(const std::string& exr_path, const Image& image, const WriteOptions& opts);

}  // namespace sweep
