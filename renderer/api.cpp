#include "renderer/api.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "renderer/base/camera.h"
#include "renderer/base/film.h"
#include "renderer/base/integrator.h"
#include "renderer/error.h"

namespace sweep {

std::unique_ptr<Scene> load_scene_json(json j, const std::string& file_for_messages,
                                       const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) apply_override(j, o, file_for_messages);
  return load_scene_json(std::move(j), file_for_messages);
}

RenderResult render_image(const Scene& scene, const RenderOptions& opts) {
  RenderResult r = render(scene, opts);
  r.image.metadata = render_metadata(scene, r);
  return r;
}

json object_labels(const Scene& scene) {
  json described = describe_scene(scene);
  json objects = json::array();
  for (auto& ob : described["objects"]) {
    json e = {{"name", ob["name"]}, {"labels", ob["labels"]}, {"depth", ob["depth"]}};
    if (ob.contains("s")) e["s"] = ob["s"];
    if (ob.contains("m")) e["m"] = ob["m"];
    objects.push_back(e);
  }
  return objects;
}

json render_metadata(const Scene& scene, const RenderResult& r) {
  json md;
  md["software"] = std::string("sweep ") + SWEEP_VERSION;
  md["sweep:version"] = SWEEP_VERSION;
  md["sweep:sceneFile"] = scene.file;
  md["sweep:sceneHash"] = scene.hash;
  md["sweep:spp"] = r.spp;
  md["sweep:seed"] = double(r.seed);  // always a double attribute (exact: seeds <= 2^53)
  md["sweep:renderSeconds"] = r.seconds;
  md["sweep:nonfiniteSamples"] = double(r.nonfinite_samples);
  md["sweep:colorSpace"] = color_space_name(scene.film.color_space);
  md["sweep:camera"] = scene.camera->describe().dump();
  md["sweep:integrator"] = scene.integrator->describe().dump();
  // The paper's dictionary, as plain attributes for tools that do not parse JSON headers.
  if (auto d = scene.camera->dictionary()) {
    json paper = dictionary_json(*d);
    for (auto it = paper.begin(); it != paper.end(); ++it) md["sweep:paper." + it.key()] = it.value();
  }
  auto ch = color_space_chromaticities(scene.film.color_space);
  md["chromaticities"] = std::vector<float>(ch.begin(), ch.end());
  // The sampler as rendered: --spp and --seed (RenderOptions) override the scene's own, and the
  // header must not say one thing in sweep:spp and another in sweep:scene.
  json described = describe_scene(scene);
  described["sampler"]["spp"] = r.spp;
  described["sampler"]["seed"] = r.seed;
  md["sweep:scene"] = described.dump();
  md["sweep:objects"] = object_labels(scene).dump();
  md.update(scene.film_plugin->metadata());  // the film's own (the spectral layout's attributes)
  return md;
}

void write_render(const std::string& exr_path, const Image& image, const WriteOptions& opts) {
  // Both files go to temporaries first; only when both are complete are they renamed. If the
  // preview's rename fails after the EXR's, the previous EXR (kept under a second name until
  // then) is put back, so the pair on disk is the old one or the new one.
  AtomicOutput exr(exr_path);
  write_exr_contents(exr, image, opts.pixel_type, exr_path);
  if (!opts.preview) {
    exr.commit();
    return;
  }
  AtomicOutput png(*opts.preview);
  auto bytes = encode_png_preview(*opts.preview, image, opts.auto_exposure ? auto_preview_exposure(image) : opts.preview_exposure);
  write_file_contents(png, bytes.data(), bytes.size(), *opts.preview);
  namespace fs = std::filesystem;
  std::error_code ec;
  // A second name (hard link) for the old EXR, never committed: the old file stays in place, so a
  // signal that removes the temporaries in between loses nothing.
  AtomicOutput backup(exr_path);
  fs::remove(backup.temp_path(), ec);  // the name was created empty and exclusively; the link takes it
  fs::create_hard_link(exr_path, backup.temp_path(), ec);
  const bool had_old = !ec;
  exr.commit();
  try {
    png.commit();
  } catch (...) {
    fs::remove(exr_path, ec);
    if (had_old) fs::rename(backup.temp_path(), exr_path, ec);
    throw;
  }
}

std::vector<std::string> sweep_range_warnings(const Scene& scene) {
  std::vector<std::string> out;
  auto d = scene.camera->dictionary();
  if (!d || !(d->w > 0)) return out;
  const std::string file = scene.file.empty() ? "scene" : scene.file;
  const double s_max = 0.5 * d->S, m_max = 0.5 * d->M_bowl;
  for (const SceneObject& o : scene.objects) {
    ObjectAtCentre c = object_at_exposure_centre(scene, o);
    auto pd = scene.camera->point_dictionary(c.position, c.velocity);
    if (!pd || !pd->in_front) continue;
    char buf[256];
    if (std::abs(pd->s) > s_max) {
      std::snprintf(buf, sizeof buf, "%s: object %s: s = %.4g lies outside the sweep, |s| <= S/2 = %.4g (its PSF is not the centre PSF)",
                    file.c_str(), o.name.c_str(), pd->s, s_max);
      out.push_back(buf);
    }
    if (pd->speed > m_max) {
      std::snprintf(buf, sizeof buf, "%s: object %s: |m| = %.4g px/s lies outside the motion range, |m| <= M/2 = A w/2 = %.4g px/s",
                    file.c_str(), o.name.c_str(), pd->speed, m_max);
      out.push_back(buf);
    }
  }
  return out;
}

}  // namespace sweep
