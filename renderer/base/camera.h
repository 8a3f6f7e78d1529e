// Cameras turn a film sample into a world-space ray. Cameras are plugins (camera/*.cpp) registered
// by the "type" a scene file names; each reads its own parameters and may use any bokeh.
//
// Conventions: camera space looks along +z with +x right and +y up; raster coordinates run from
// (0,0) at the top-left corner of the film to (width, height). The exposure is [-T/2, T/2]
// seconds; a CameraSample carries the normalised time u ∈ [0,1) (t = (u − ½)·T), which is also the
// object time handed to Embree.
#pragma once
#include <memory>
#include <optional>

#include "renderer/params.h"
#include "renderer/ray.h"
#include "renderer/registry.h"

namespace sweep {

// A per-pixel re-parametrisation of the lens and time samples (issue #17, camera/lens_time_aim.h).
// A swept lens images a point of slope s moving at m pixels/s through lens point p (unit disc) at
// normalised time τ at its own raster offset a·(τ − τ_s)·(p + μ) + const (the ray's offset minus
// the point's motion since mid-exposure): the offset depends on (p, τ) only
// through w = (τ − τ_s)·(p + μ). An aimed sample draws w from the first two lens-and-time
// uniforms and (p, τ) along the line of that w from the third, with the weight that keeps the
// estimate unbiased, so the point's image is stratified in two dimensions instead of three. The
// aim comes from what the pixel's central ray hits; a wrong aim costs variance, never bias.
struct LensTimeAim {
  double tau_s = 0.5;  // when the aimed point is in focus (normalised time; may lie outside [0,1))
  Vec2 mu{0, 0};       // its image motion over the exposure in units of the sweep's blur, a·μ = −m·T
};

struct CameraSample {
  Vec2 film;    // raster position
  Vec2 lens;    // uniform in [0,1)²; the bokeh maps it onto the aperture
  float time;   // uniform in [0,1)
  const LensTimeAim* aim = nullptr;  // lens and time drawn jointly for this aim (cameras that offer aim())
};

struct CameraRay {
  Ray ray;
  float weight = 1;  // throughput of the lens (the bokeh's transmittance), lens_time_weight included
  // The part of `weight` that corrects an aimed sample's lens-time density (CameraSample::aim):
  // 1 otherwise; 0 for an aimed sample that no lens-time point realises (not traced). AOVs carry
  // it too and are normalised by its sum (PixelAccumulator::add_aov): a constant AOV stays exact.
  float lens_time_weight = 1;
};

struct FilmGeometry {
  int width = 0, height = 0;
};

// The paper's dictionary of a lens camera (docs/paper-dictionary.md): A (bokeh diameter in pixels
// per unit slope), w (sweep rate, slope per second), S (slope span swept), T (exposure, s), the
// motion ranges M_disc = A·w/√3 and M_bowl = A·w (pixels/s), and the pixel scale (normalised
// image-plane units per raster pixel at the reference sensor distance).
struct CameraDictionary {
  double A = 0, w = 0, S = 0, T = 0, M_disc = 0, M_bowl = 0, pixel_scale = 0;
};

// The dictionary's per-point quantities: slope s = 1/z − D_c, image motion m (raster px/s, y
// down), in-focus time. `in_front` false: the point is behind the camera and nothing else is set.
struct PointDictionary {
  bool in_front = false;
  double s = 0;
  double m[2] = {0, 0};
  double speed = 0;                     // |m|
  std::optional<double> in_focus_time;  // seconds from the exposure centre; unset without a sweep
  double depth_velocity = 0;            // camera-space dz/dt (the paper's model assumes 0)
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual std::optional<CameraRay> generate_ray(const CameraSample& s) const = 0;
  // Exposure duration T in seconds.
  virtual float exposure() const = 0;
  // Everything needed to reproduce the camera, for `sweep info` and EXR headers. Output only:
  // code that needs a camera quantity uses the typed accessors below, never this JSON.
  virtual json describe() const = 0;
  // Normalised image-plane units per raster pixel (0 if the camera has no such scale).
  virtual double pixel_scale() const { return 0; }
  // The paper's dictionary, for cameras that have one (thin_lens, focus_sweep).
  virtual std::optional<CameraDictionary> dictionary() const { return std::nullopt; }
  // Per-point dictionary; `p` world position at the exposure centre, `v` world velocity
  // (units/s). nullopt for cameras without the dictionary.
  virtual std::optional<PointDictionary> point_dictionary(Vec3 p, Vec3 v) const { return std::nullopt; }
  // point_dictionary() as JSON for `sweep info` and headers ({} without a dictionary).
  json describe_point(Vec3 p, Vec3 v) const;
  // World-to-camera transform (for depth AOVs, labels and analysis).
  virtual const Affine& world_to_camera() const = 0;
  // The inverse of point_dictionary: the world position and velocity of a point imaged at
  // `raster` (at the exposure centre) with slope s and image motion m (raster pixels/s, y down).
  // nullopt for cameras without that dictionary.
  struct Placement {
    Vec3 position, velocity;
  };
  virtual std::optional<Placement> place(double s, Vec2 m, Vec2 raster) const { return std::nullopt; }
  // The aim (above) for a point at world position `p` at the exposure centre moving at `v`
  // (units/s); nullopt where the camera does not aim its samples (no sweep, a bokeh without
  // chord integrals, the point behind the camera). generate_ray() then ignores CameraSample::aim.
  virtual std::optional<LensTimeAim> aim(Vec3 p, Vec3 v) const { return std::nullopt; }
  // Whether aim() can ever return an aim: the render traces each pixel's central ray only then.
  virtual bool aims_samples() const { return false; }
  // The ray from raster point `film` through the lens centre at normalised time `time`, whatever
  // the bokeh's sampler maps (½, ½) to: what a pixel is aimed at (renderer/render.cpp).
  virtual std::optional<CameraRay> central_ray(Vec2 film, float time) const { return generate_ray(CameraSample{film, {0.5f, 0.5f}, time}); }
};

// The dictionary as JSON (sweep info, EXR headers): {"A", "w", "S", "T", "M_disc", "M_bowl"}.
json dictionary_json(const CameraDictionary& d);

using CameraRegistry = Registry<Camera, Params&, const FilmGeometry&>;
std::unique_ptr<Camera> make_camera(Params& p, const FilmGeometry& film);

// Camera placement shared by all cameras: "look_at": {"eye", "target", "up"} or "transform"
// (a transform list as for objects, camera to world), default at the origin looking along -z.
Affine parse_camera_to_world(Params& p);
// Exposure "exposure" (seconds, > 0, default 1) and "shutter": "box" (the only shutter for now).
float parse_exposure(Params& p);

}  // namespace sweep
