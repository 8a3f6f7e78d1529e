// The scenes of a camera comparison (`sweep compare`), built as scene JSON from one scene whose
// camera is a focus sweep, so that the scene loader stays the one validator:
//
//   a bokeh camera ("disc", "bowl", "clipped_bowl", any registered bokeh): the scene's own focus
//       sweep with only camera.bokeh replaced;
//   "normal": a static thin lens with the same lens, aperture, exposure and image scale, focused
//       on the focus object (default: the sweep centre, z = 1/D_c);
//   the ground truth: a pinhole with the same image scale (the focus sweep's compensated
//       magnification maps a point through the lens centre exactly as a pinhole at v_ref does),
//       every object frozen at t = 0 (or at its in-focus time), with the objectId and Z AOVs;
//   the PSF check: the camera alone with a small emitting disc at the film centre.
//
// Every variant keeps the film mapping of the original, so the images can be compared pixel by
// pixel: the cameras get a `fov` computed from the original's pixel scale (normalised image-plane
// units per pixel at v_ref), which for the thin lens also keeps A = D/pixel_scale. Objects placed
// with `placement` (which is resolved through the camera's dictionary) are first rewritten as an
// explicit translation and velocity, so a camera with another dictionary sees them where the
// original camera put them.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "renderer/scene.h"

namespace sweep::study {

// "normal" or a bokeh type name.
inline constexpr const char* kNormalCamera = "normal";

// Throws InputError (naming the scene file) unless the scene's camera is a focus sweep with the
// paper's dictionary (A > 0, w > 0).
void require_focus_sweep(const Scene& scene);

// The scene's objects with placements rewritten as translate + velocity (see above).
json with_placements_resolved(const Scene& scene);

// Sweep-centre depth z_c = 1/D_c (camera space, along the axis).
double sweep_centre_depth(const Scene& scene);
// Camera-space depth of an object's reference point at t = 0; InputError for an unknown name
// (listing the scene's objects).
double object_depth(const Scene& scene, const std::string& object);

// The scene JSON for camera `name` ("normal" or a bokeh type); `focus_depth` is where the normal
// camera focuses (ignored for bokeh cameras).
json camera_scene_json(const Scene& scene, const std::string& name, double focus_depth);

// The sharp reference: pinhole, objects frozen at t = 0, AOVs objectId and Z. With
// `at_in_focus_time`, each moving object is frozen instead at its in-focus time s/w (clamped to
// the exposure), where a focus sweep's deconvolution restores it (docs/compare.md).
json ground_truth_json(const Scene& scene, bool at_in_focus_time = false);
// The time (seconds from the exposure centre) at which the scene's focus sweep has the object in
// focus, clamped to the exposure; 0 for an object the camera has no dictionary for.
double in_focus_time(const Scene& scene, const SceneObject& object);

// A point source for checking a camera's PSF: the camera of `camera_scene` (a loaded camera_scene_json)
// on an odd size x size film with the same pixel scale, and an emitting disc facing the camera,
// `diameter_px` pixels across in the image, at the centre of the film's centre pixel, at slope 0
// and at rest (for a focus sweep: the sweep centre; for a thin lens: its focus distance).
json point_source_json(const Scene& camera_scene, int size, double diameter_px, int spp);

}  // namespace sweep::study
