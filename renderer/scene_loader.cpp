// Scene files (JSON): see scenes/README.md for the format. Top-level keys: film, sampler,
// integrator, camera, materials, lights, objects. Every value is read through Params, so unknown
// keys, wrong types and out-of-range values are errors naming the file and the JSON path.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "renderer/base/film.h"
#include "renderer/base/integrator.h"
#include "renderer/input_file.h"
#include "renderer/pbrt/translate.h"
#include "renderer/plugin_loader.h"
#include "renderer/scene.h"

namespace sweep {

Scene::~Scene() = default;

namespace {

std::string hex_hash(const std::string& s) {
  // FNV-1a, 64-bit: identifies the resolved scene in output headers (not a security hash).
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)h);
  return buf;
}

// A camera whose parameters each pass their own checks can still combine into rays Embree cannot
// trace (ray.h): an aperture of 1e30 m, an f-number of 1e-30. Probe the extremes of every sample
// dimension (film corners and centre, lens corners and centre, start, middle and end of the
// exposure): the origin moves linearly with the lens and the time, so the extremes bound it.
void refuse_untraceable_camera(const Camera& cam, int width, int height, const std::string& file) {
  const float xs[3] = {0.f, 0.5f * float(width), float(width)}, ys[3] = {0.f, 0.5f * float(height), float(height)};
  const float us[3] = {0.f, 0.5f, 0.99999f}, ts[3] = {0.f, 0.5f, 0.99999f};
  for (float x : xs)
    for (float y : ys)
      for (float u : us)
        for (float v : us)
          for (float t : ts) {
            CameraSample s;
            s.film = {x, y};
            s.lens = {u, v};
            s.time = t;
            auto r = cam.generate_ray(s);
            if (!r || ray_traceable(r->ray.o, r->ray.d)) continue;
            char msg[256];
            std::snprintf(msg, sizeof msg,
                          "the parameters combine into rays that cannot be traced (origin %.3g %.3g %.3g, direction %.3g %.3g %.3g): "
                          "an aperture, focal length or transform far out of range",
                          double(r->ray.o.x), double(r->ray.o.y), double(r->ray.o.z), double(r->ray.d.x), double(r->ray.d.y),
                          double(r->ray.d.z));
            throw InputError(located(file, "camera", msg));
          }
}

// film.filter: see renderer/pixel_filter.h for the definitions; the defaults are pbrt-v4's for its
// filters (gaussian_pbrt, mitchell, lanczos), so a pbrt scene's filter carries over by name.
PixelFilter parse_filter(Params& p) {
  Params fp = p.child("filter");
  static const std::vector<std::string> names = {"box", "tent", "gaussian", "gaussian_pbrt", "mitchell", "lanczos"};
  const std::string t = fp.get_enum("type", names, "box");
  FilterParams f;
  f.type = FilterType(std::find(names.begin(), names.end(), t) - names.begin());
  double default_radius = 1.5;
  if (f.type == FilterType::Box) default_radius = 0.5;
  if (f.type == FilterType::Tent) default_radius = 1;
  if (f.type == FilterType::Mitchell) default_radius = 2;
  if (f.type == FilterType::Lanczos) default_radius = 4;
  // Beyond 64 px a filter is a blur, not a reconstruction filter (and the table's bins grow coarse).
  f.radius = fp.get_float("radius", default_radius, Range{0, 64, true, false});
  if (f.type == FilterType::Gaussian || f.type == FilterType::GaussianPbrt)
    f.sigma = fp.get_float("sigma", 0.5, Range{1e-3, 1e3, false, false});
  if (f.type == FilterType::Mitchell) {
    f.b = fp.get_float("b", 1.0 / 3, Range::between(-10, 10));
    f.c = fp.get_float("c", 1.0 / 3, Range::between(-10, 10));
  }
  if (f.type == FilterType::Lanczos) f.tau = fp.get_float("tau", 3, Range{1e-3, 1e3, false, false});
  fp.check_unused();
  PixelFilter filter(f);
  // A filter whose weights cannot be normalised (its integral 0 or negative: B, C far from the
  // usual, or a sigma so small that nothing of the gaussian_pbrt remains).
  if (!(filter.integral() > 0) || !std::isfinite(filter.integral()))
    fp.fail("type", "the " + t + " filter with these parameters integrates to " + json(filter.integral()).dump() +
                        " over its support; its weights need a positive integral");
  return filter;
}

FilmSettings parse_film(Params& p) {
  FilmSettings f;
  if (p.has("resolution")) {
    auto r = p.get_numbers("resolution");
    if (r.size() != 2 || r[0] < 1 || r[1] < 1 || r[0] != std::floor(r[0]) || r[1] != std::floor(r[1]) ||
        r[0] > 65536 || r[1] > 65536)
      p.fail("resolution", "expected [width, height], positive integers up to 65536");
    // 2^28 pixels (16384², 3 GB of RGB floats before AOVs): beyond that the allocation, not the
    // render, is what fails.
    if (r[0] * r[1] > double(1 << 28)) p.fail("resolution", "at most 2^28 pixels (16384 x 16384)");
    f.width = int(r[0]);
    f.height = int(r[1]);
  }
  if (p.has("filter")) f.filter = parse_filter(p);
  std::string cs = p.get_enum("color_space", {"srgb", "acescg", "xyz"}, "srgb");
  f.color_space = parse_color_space(cs);
  f.half = p.get_enum("pixel_type", {"float", "half"}, "float") == "half";
  return f;  // the rest of the object is the film plugin's (make_film checks it)
}

}  // namespace

void apply_override(json& scene, const std::string& assignment, const std::string& file) {
  const std::string where = file.empty() ? "" : file + ": ";
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(where + "--set " + assignment + ": expected PATH=VALUE");
  std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  // Split "a.b[2].c" or "a.b.2.c" into keys.
  std::vector<std::string> keys;
  std::string cur;
  for (char c : path) {
    if (c == '.' || c == '[' || c == ']') {
      if (!cur.empty()) keys.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) keys.push_back(cur);
  if (keys.empty()) throw InputError(where + "--set " + assignment + ": empty path");
  // Each key may create a level of nesting, and copying JSON recurses once a level: a path of
  // 60000 keys overflowed the stack. Scenes are bounded by the same depth as parsed files.
  if (keys.size() > size_t(kMaxJsonDepth))
    throw InputError(where + "--set " + assignment.substr(0, 60) + "...: path deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  // One walk for both uses: an assignment creates missing intermediate objects, a removal
  // ("PATH=null", e.g. a key the new camera type does not take) needs the whole path to exist.
  const bool remove = value == "null";
  // A long value is shortened in messages (they stay one readable line).
  const std::string shown = assignment.size() > 120 ? assignment.substr(0, 117) + "..." : assignment;
  const std::string fail = where + "--set " + shown + ": ";
  json* node = &scene;
  std::string walked;
  for (size_t i = 0; i + 1 < keys.size() + (remove ? 0 : 1); ++i) {
    const std::string& k = keys[i];
    bool last = i + 1 == keys.size();
    // Named as scene errors name it: objects[7].name, whichever spelling --set was given.
    walked += node->is_array() ? "[" + k + "]" : (walked.empty() ? "" : ".") + k;
    if (node->is_array()) {
      char* end = nullptr;
      long idx = std::strtol(k.c_str(), &end, 10);
      if (*end || idx < 0 || size_t(idx) >= node->size()) throw InputError(fail + walked + ": no such array element");
      node = &(*node)[size_t(idx)];
    } else if (node->is_object()) {
      if (!node->contains(k)) {
        if (remove) throw InputError(fail + walked + ": no such value to remove");
        if (!last) (*node)[k] = json::object();
      }
      node = &(*node)[k];
    } else {
      throw InputError(fail + walked + ": parent is not an object or array");
    }
  }
  if (remove) {
    if (!node->is_object() || !node->contains(keys.back())) throw InputError(fail + "no such value to remove");
    node->erase(keys.back());
    return;
  }
  json v;
  if (json_depth(value, kMaxJsonDepth) > kMaxJsonDepth)
    throw InputError(fail + "value nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  try {
    v = json::parse(value);
  } catch (const json::out_of_range&) {  // 1e400: a number, but beyond a double
    throw InputError(fail + "number out of range (beyond a double)");
  } catch (const json::parse_error&) {
    v = value;  // a bare word is a string: --set camera.bokeh.type=bowl
  }
  *node = v;
}

std::unique_ptr<Scene> load_scene(const std::string& path, const std::vector<std::string>& overrides, bool pbrt_colors) {
  // A pbrt-v4 scene is translated in memory: the JSON loader below stays the one validator, and
  // relative paths in the translation are relative to the pbrt file's folder, as `file` is.
  json j = pbrt::is_pbrt_path(path)
               ? pbrt::import_pbrt(path, {std::filesystem::path(path).parent_path().string(), false, path, pbrt_colors}).scene
               : parse_json_input(read_text_input(path, "scene file"), path);
  for (auto& o : overrides) apply_override(j, o, path);
  return load_scene_json(std::move(j), path);
}

std::unique_ptr<Scene> load_scene_json(json j, const std::string& file) {
  auto scene = std::make_unique<Scene>();
  scene->file = file;
  scene->resolved = j;
  try {
    scene->hash = hex_hash(j.dump());
  } catch (const json::type_error&) {  // a string that is not UTF-8 (from a caller's JSON value)
    throw InputError(file + ": a string in the scene is not valid UTF-8");
  }
  Params root(scene->resolved, file, "");
  // Plugins first: the rest of the scene may name what they register.
  if (root.has("plugins")) {
    const json& list = root.get_json("plugins");
    if (!list.is_array()) root.fail("plugins", "expected an array of plugin files or names");
    std::string base = std::filesystem::path(file).parent_path().string();
    for (size_t i = 0; i < list.size(); ++i) {
      std::string at = root.path_of("plugins") + "[" + std::to_string(i) + "]";
      if (!list[i].is_string()) throw InputError((file.empty() ? "" : file + ": ") + at + ": expected a file path or plugin name");
      load_plugin(list[i].get<std::string>(), base, (file.empty() ? "" : file + ": ") + at);
    }
  }

  {
    json empty = json::object();
    Params fp = root.has("film") ? root.child("film") : Params(empty, file, "film");
    scene->film = parse_film(fp);
    scene->film_plugin = make_film(fp, scene->film);
  }
  if (root.has("sampler")) {
    Params sp = root.child("sampler");
    sp.get_enum("type", {"sobol"}, "sobol");
    scene->spp = sp.get_int("spp", 16, Range::at_least(1));
    scene->seed = sp.get_seed("seed", 0);
    sp.check_unused();
  }
  {
    json empty = json::object();
    Params ip = root.has("integrator") ? root.child("integrator") : Params(empty, file, "integrator");
    scene->integrator = make_integrator(ip);
  }
  {
    // The image's size is known once the film and the integrator are: every channel (R, G, B,
    // spectral buckets, AOVs) times every pixel. Refused here, before anything is allocated: a
    // resolution and a channel list that each look modest can multiply into tens of GB.
    const double channels = double(scene->film_plugin->channels(*scene->integrator).size());
    const double gib = double(scene->film.width) * scene->film.height * channels * sizeof(float) / double(1 << 30);
    if (gib > kMaxImageGiB) {
      char msg[200];
      std::snprintf(msg, sizeof msg, "%d x %d pixels with %.0f channels need %.1f GiB of image: at most %.0f GiB",
                    scene->film.width, scene->film.height, channels, gib, kMaxImageGiB);
      throw InputError(located(file, "film.resolution", msg));
    }
  }
  {
    Params cp = root.child("camera");
    scene->camera = make_camera(cp, {scene->film.width, scene->film.height});
    refuse_untraceable_camera(*scene->camera, scene->film.width, scene->film.height, file);
  }
  const float T = scene->camera->exposure();

  std::map<std::string, MaterialPtr> materials;
  if (root.has("materials")) {
    const json& mats = root.get_json("materials");
    if (!mats.is_object()) root.fail("materials", "expected an object of named materials");
    Params mp = root.child("materials");
    for (auto it = mats.begin(); it != mats.end(); ++it) {
      Params one = mp.child(it.key());
      materials[it.key()] = make_material(one);
    }
  }

  auto object_params = root.children("objects");
  std::set<std::string> names;
  for (size_t i = 0; i < object_params.size(); ++i) {
    Params& op = object_params[i];
    SceneObject o;
    o.index = int(i);
    o.name = op.get_string("name", "object" + std::to_string(i));
    if (!names.insert(o.name).second) op.fail("name", "duplicate object name \"" + o.name + "\"");
    if (op.has("labels")) {
      o.labels = op.get_json("labels");
      if (!o.labels.is_object()) op.fail("labels", "expected an object");
    }
    Params sp = op.child("shape");
    ShapePtr shape = make_shape(sp);
    o.motion = parse_motion(op, T);
    if (op.has("placement")) {
      // Position and velocity in the paper's units, resolved by the camera's dictionary.
      if (op.has("motion")) op.fail("placement", "cannot be combined with motion (placement sets the velocity)");
      Params pl = op.child("placement");
      double s_slope = pl.get_number("s", 0.0);
      Vec2 m = pl.get_vec2("m", Vec2{0, 0});
      Vec2 raster = pl.get_vec2("raster", Vec2{0.5f * scene->film.width, 0.5f * scene->film.height});
      pl.check_unused();
      auto placed = scene->camera->place(s_slope, m, raster);
      if (!placed) op.fail("placement", "needs a camera with the paper's dictionary (focus_sweep or thin_lens) and a point in front of it");
      const Affine base = o.motion.steps()[0];
      Vec3 P = placed->position, V = placed->velocity;
      if (V == Vec3{0, 0, 0}) o.motion = Motion(Affine::translate(P) * base);
      else o.motion = Motion({Affine::translate(P - V * (T / 2)) * base, Affine::translate(P + V * (T / 2)) * base});
    }
    if (o.motion.is_static()) {
      if (auto baked = shape->transformed(o.motion.steps()[0])) {
        o.shape = baked;
        o.motion = Motion();
      } else {
        o.shape = shape;
        o.instanced = true;
      }
    } else {
      o.shape = shape;
      o.instanced = true;
    }
    if (op.has("material")) {
      const json& mv = op.get_json("material");
      if (mv.is_string()) {
        auto it = materials.find(mv.get<std::string>());
        if (it == materials.end()) op.fail("material", "no material named \"" + mv.get<std::string>() + "\" in materials");
        o.material = it->second;
      } else {
        Params inline_mat = op.child("material");
        o.material = make_material(inline_mat);
      }
    }
    if (op.has("emission")) {
      Params ep = op.child("emission");
      o.emission = parse_spectrum(ep, "radiance", SpectrumKind::Illuminant);
      o.two_sided_emission = ep.get_bool("two_sided", false);
      ep.check_unused();
    }
    if (!o.material && !o.emission) op.fail("needs a material or an emission (or both)");
    if (o.material) {
      const Material& m = *o.material;
      o.traits = {m.is_unlit(), m.is_delta(), m.uses_lobe_choice(), m.may_pass_through()};
      if (o.traits.may_pass_through) scene->any_pass_through = true;
    }
    op.check_unused();
    scene->objects.push_back(std::move(o));
  }

  // Scene bounds, for the power of environment lights.
  float radius = 1;
  for (auto& o : scene->objects) {
    auto [c, r] = o.shape->bounding_sphere();
    radius = std::max(radius, length(o.world_point(c, 0.5f)) + r);
  }
  for (auto& o : scene->objects) {
    if (!o.emission) continue;
    o.light = int(scene->lights.size());
    scene->lights.push_back(make_area_light(o));
  }
  if (root.has("lights")) {
    for (auto& lp : root.children("lights")) {
      scene->lights.push_back(make_environment_light(lp, radius));
      scene->environment_lights.push_back(int(scene->lights.size()) - 1);
    }
  }
  std::vector<float> powers;
  for (auto& l : scene->lights) {
    powers.push_back(l->light_sampled() ? std::max(l->power(), 1e-12f) : 0.f);
    scene->sampled_lights += l->light_sampled();
  }
  if (scene->sampled_lights > 0) scene->light_choice = Distribution1D(powers);
  root.check_unused();

  scene->accel.build(scene->objects);
  return scene;
}

ObjectAtCentre object_at_exposure_centre(const Scene& s, const SceneObject& o) {
  Vec3 c_obj = o.reference_point();
  return {o.world_point(c_obj, 0.5f), o.instanced ? o.motion.velocity(c_obj, s.camera->exposure()) : Vec3{0, 0, 0}};
}

json describe_scene(const Scene& s) {
  json j;
  j["file"] = s.file;
  j["hash"] = s.hash;
  j["film"] = s.film_plugin->describe();
  j["film"]["resolution"] = {s.film.width, s.film.height};
  j["film"]["color_space"] = color_space_name(s.film.color_space);
  j["sampler"] = {{"spp", s.spp}, {"seed", s.seed}};
  j["integrator"] = s.integrator->describe();
  j["camera"] = s.camera->describe();
  const Affine& w2c = s.camera->world_to_camera();
  j["lights"] = json::array();
  for (size_t i = 0; i < s.lights.size(); ++i) {
    json l = s.lights[i]->describe();
    l["selection_probability"] = s.light_pmf(int(i));
    j["lights"].push_back(l);
  }
  j["objects"] = json::array();
  for (auto& o : s.objects) {
    auto [p, v] = object_at_exposure_centre(s, o);
    Vec3 pc = w2c.point(p);
    json oj = {{"name", o.name},
               {"index", o.index},
               {"shape", o.shape->type()},
               {"position", {p.x, p.y, p.z}},
               {"depth", pc.z},
               {"velocity", {v.x, v.y, v.z}},
               {"moving", !o.motion.is_static()},
               {"time_steps", o.motion.steps().size()},
               {"emissive", bool(o.emission)},
               {"labels", o.labels}};
    json extra = s.camera->describe_point(p, v);
    for (auto it = extra.begin(); it != extra.end(); ++it) oj[it.key()] = it.value();
    j["objects"].push_back(oj);
  }
  return j;
}

}  // namespace sweep
