// A loaded scene: everything a render needs, resolved from the scene file and its overrides.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "renderer/base/camera.h"
#include "renderer/color.h"
#include "renderer/embree_scene.h"
#include "renderer/light.h"
#include "renderer/pixel_filter.h"
#include "renderer/sampling.h"
#include "renderer/scene_object.h"

namespace sweep {

class Integrator;
class Film;

struct FilmSettings {
  int width = 256, height = 256;
  PixelFilter filter;          // box, radius 0.5 px, unless the scene says otherwise
  ColorSpace color_space = ColorSpace::LinearSrgb;
  bool half = false;           // EXR pixel type
};
// The keys of the scene's `film` object beyond these (`type` and the type's own) belong to the
// film plugin (renderer/base/film.h), Scene::film_plugin.

// The largest image (all channels of all pixels, float32) a scene may ask for.
constexpr double kMaxImageGiB = 4;

struct Scene {
  std::string file;           // the scene file, "" for a scene built in memory
  std::string hash;           // hex hash of the resolved scene JSON (file + overrides)
  json resolved;              // the scene JSON after overrides
  FilmSettings film;
  std::unique_ptr<Film> film_plugin;  // `film.type`: accumulates and writes the pixels
  int spp = 16;
  uint64_t seed = 0;
  std::vector<SceneObject> objects;
  std::vector<std::unique_ptr<Light>> lights;
  Distribution1D light_choice;  // proportional to light power, 0 for lights not light-sampled
  int sampled_lights = 0;       // lights that next-event estimation chooses from
  std::vector<int> environment_lights;  // indices into lights
  std::unique_ptr<Camera> camera;
  std::unique_ptr<Integrator> integrator;
  EmbreeScene accel;
  bool any_pass_through = false;  // some material lets shadow rays through (cut-outs)

  const SceneObject& object(int i) const { return objects[i]; }
  // Light choice probability of light `i`.
  float light_pmf(int i) const { return light_choice.pmf(i); }
  ~Scene();
};

// Sets a scene value by its path: "camera.fov=30", "objects[1].motion.velocity=[1,0,0]",
// "objects.1.name=fish". The value is JSON if it parses as JSON, else a string. Throws InputError
// for a path that does not exist up to its last element.
void apply_override(json& scene, const std::string& assignment, const std::string& file = "");

// Reads, overrides and loads a scene file. Errors name the file and the JSON path.
// `pbrt_colors`: a .pbrt scene is imported with pbrt-v4's RGB upsampling (ImportOptions::pbrt_colors);
// ignored for JSON scenes, whose colours say their own "upsampling".
std::unique_ptr<Scene> load_scene(const std::string& path, const std::vector<std::string>& overrides = {},
                                  bool pbrt_colors = false);
std::unique_ptr<Scene> load_scene_json(json j, const std::string& file_for_messages);

// An object's reference point (its bounding sphere's centre) in world space at the exposure centre,
// and its velocity there (units/s): what the camera's point dictionary (s, m) is taken of.
struct ObjectAtCentre {
  Vec3 position, velocity;
};
ObjectAtCentre object_at_exposure_centre(const Scene& s, const SceneObject& o);

// What the scene resolves to (camera, lights, objects, motion), for `sweep info` and headers.
json describe_scene(const Scene& s);

}  // namespace sweep
