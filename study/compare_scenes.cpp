#include "study/compare_scenes.h"

#include <algorithm>
#include <cmath>

#include "renderer/error.h"

namespace sweep::study {
namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;

std::string scene_name(const Scene& s) { return s.file.empty() ? "scene" : s.file; }

CameraDictionary dictionary_of(const Scene& s) {
  auto d = s.camera->dictionary();
  if (!d) throw InputError(scene_name(s) + ": camera: " + s.resolved["camera"].value("type", "?") +
                           " has no focus-sweep dictionary (compare needs a focus_sweep camera)");
  return *d;
}

// The fov (degrees along the shorter film axis) that gives `pixel_scale` on a w x h film.
double fov_for(double pixel_scale, int w, int h) { return 2 * std::atan(0.5 * pixel_scale * std::min(w, h)) * kDegrees; }

// The keys every variant camera keeps from the original: where it is and how long it exposes.
json placement_and_exposure(const json& cam) {
  json out = json::object();
  for (const char* k : {"look_at", "transform", "exposure", "shutter"})
    if (cam.contains(k)) out[k] = cam[k];
  return out;
}

json affine_json(const Affine& a) {
  json m = json::array();
  for (float v : a.m) m.push_back(v);
  return m;
}

json vec_json(Vec3 v) { return json::array({v.x, v.y, v.z}); }

Vec3 position_at_slope_zero(const Scene& s) {
  Vec2 centre{0.5f * s.film.width, 0.5f * s.film.height};
  auto placed = s.camera->place(0, Vec2{0, 0}, centre);
  if (!placed) throw InputError(scene_name(s) + ": camera: cannot place a point at slope 0");
  return placed->position;
}

}  // namespace

void require_focus_sweep(const Scene& scene) {
  const std::string type = scene.resolved["camera"].value("type", "");
  CameraDictionary d = dictionary_of(scene);
  if (type != "focus_sweep" || !(d.w > 0) || !(d.A > 0))
    throw InputError(scene_name(scene) + ": camera: compare needs a focus_sweep camera with a sweep (got " +
                     (type.empty() ? std::string("none") : type) + ", w = " + std::to_string(d.w) + ")");
}

json with_placements_resolved(const Scene& scene) {
  json j = scene.resolved;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    json& o = j["objects"][i];
    if (!o.contains("placement")) continue;
    const json& pl = o["placement"];
    Vec2 m{0, 0}, raster{0.5f * scene.film.width, 0.5f * scene.film.height};
    if (pl.contains("m")) m = Vec2{pl["m"][0].get<float>(), pl["m"][1].get<float>()};
    if (pl.contains("raster")) raster = Vec2{pl["raster"][0].get<float>(), pl["raster"][1].get<float>()};
    auto placed = scene.camera->place(pl.value("s", 0.0), m, raster);
    if (!placed) throw InputError(scene_name(scene) + ": objects[" + std::to_string(i) + "].placement: cannot be resolved");
    json steps = o.contains("transform") ? o["transform"] : json::array();
    steps.push_back({{"translate", vec_json(placed->position)}});
    o["transform"] = steps;
    Vec3 v = placed->velocity;
    if (v.x != 0 || v.y != 0 || v.z != 0) o["motion"] = {{"velocity", vec_json(v)}};
    o.erase("placement");
  }
  return j;
}

double sweep_centre_depth(const Scene& scene) {
  return scene.camera->world_to_camera().point(position_at_slope_zero(scene)).z;
}

double object_depth(const Scene& scene, const std::string& object) {
  for (const SceneObject& o : scene.objects)
    if (o.name == object) return scene.camera->world_to_camera().point(object_at_exposure_centre(scene, o).position).z;
  std::string names;
  for (const SceneObject& o : scene.objects) names += (names.empty() ? "" : ", ") + o.name;
  throw InputError(scene_name(scene) + ": no object named \"" + object + "\" (objects: " + names + ")");
}

json camera_scene_json(const Scene& scene, const std::string& name, double focus_depth) {
  require_focus_sweep(scene);
  json j = with_placements_resolved(scene);
  const json& cam = scene.resolved["camera"];
  if (name != kNormalCamera) {
    j["camera"]["bokeh"] = {{"type", name}};
    return j;
  }
  json c = placement_and_exposure(cam);
  c["type"] = "thin_lens";
  for (const char* k : {"focal_length", "f_number", "aperture_radius", "aperture_diameter"})
    if (cam.contains(k)) c[k] = cam[k];
  c["fov"] = fov_for(dictionary_of(scene).pixel_scale, scene.film.width, scene.film.height);
  c["focus_distance"] = focus_depth;
  c["bokeh"] = {{"type", "disc"}};
  j["camera"] = c;
  return j;
}

double in_focus_time(const Scene& scene, const SceneObject& object) {
  ObjectAtCentre c = object_at_exposure_centre(scene, object);
  auto pd = scene.camera->point_dictionary(c.position, c.velocity);
  if (!pd || !pd->in_front || !pd->in_focus_time) return 0;
  const double half = 0.5 * scene.camera->exposure();
  return std::clamp(*pd->in_focus_time, -half, half);
}

json ground_truth_json(const Scene& scene, bool at_in_focus_time) {
  json j = with_placements_resolved(scene);
  const json& cam = scene.resolved["camera"];
  json c = placement_and_exposure(cam);
  c["type"] = "pinhole";
  c["fov"] = fov_for(dictionary_of(scene).pixel_scale, scene.film.width, scene.film.height);
  j["camera"] = c;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    json& oj = j["objects"][i];
    if (!oj.contains("motion")) continue;
    // Frozen where the object is at the exposure centre (or at its in-focus time): its whole
    // object-to-world transform then.
    const double t01 = 0.5 + (at_in_focus_time ? in_focus_time(scene, o) / scene.camera->exposure() : 0.0);
    oj["transform"] = json::array({{{"matrix", affine_json(o.motion.at(float(t01)))}}});
    oj.erase("motion");
  }
  json& integ = j["integrator"];
  if (!integ.is_object()) integ = json::object();
  if (integ.value("type", "path") != "path") integ = {{"type", "path"}};
  integ["aovs"] = json::array({"objectId", "Z"});
  return j;
}

json point_source_json(const Scene& camera_scene, int size, double diameter_px, int spp) {
  CameraDictionary d = dictionary_of(camera_scene);
  const Affine& w2c = camera_scene.camera->world_to_camera();
  Vec3 forward = w2c.inverse().vector(Vec3{0, 0, 1});
  double z = w2c.point(position_at_slope_zero(camera_scene)).z;
  json cam = camera_scene.resolved["camera"];
  cam.erase("sensor_width");
  cam["fov"] = fov_for(d.pixel_scale, size, size);
  json j = {
      {"_comment", "PSF check of sweep compare: an emitting disc at slope 0, at rest, at the film centre"},
      {"film", {{"resolution", {size, size}}, {"filter", {{"type", "box"}, {"radius", 0.5}}}, {"color_space", "xyz"}}},
      {"sampler", {{"spp", spp}, {"seed", 0}}},
      {"integrator", {{"type", "path"}, {"max_depth", 1}}},
      {"camera", cam},
      {"objects", json::array({{{"name", "point"},
                                {"shape", {{"type", "disc"}, {"center", {0, 0, 0}}, {"normal", vec_json(forward)},
                                           {"radius", 0.5 * diameter_px * d.pixel_scale * z}}},
                                {"placement", {{"s", 0}, {"m", {0, 0}}}},
                                {"emission", {{"radiance", 1.0}, {"two_sided", true}}}}})}};
  return j;
}

}  // namespace sweep::study
