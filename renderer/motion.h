// Object-to-world transforms over the exposure. Time is normalised: 0 at shutter open, 1 at close
// (Embree's ray.time). Embree interpolates linearly between equally spaced time steps, and at()
// interpolates the same matrices the same way, so shading sees exactly the geometry Embree hit.
#pragma once
#include <vector>

#include "renderer/math.h"
#include "renderer/params.h"

namespace sweep {

class Motion {
 public:
  Motion() : steps_{Affine{}} {}
  explicit Motion(Affine fixed) : steps_{fixed} {}
  // Equally spaced time steps over [0, 1]; one step means static.
  explicit Motion(std::vector<Affine> steps) : steps_(std::move(steps)) {}
  bool is_static() const { return steps_.size() == 1; }
  const std::vector<Affine>& steps() const { return steps_; }
  Affine at(float time01) const;
  // World-space velocity (units per second) of an object-space point at the exposure centre, by
  // central difference over the whole exposure of duration `exposure` seconds.
  Vec3 velocity(Vec3 p_object, float exposure) const;

 private:
  std::vector<Affine> steps_;
};

// Parses an object's "transform" (a list of {"translate"|"scale"|"rotate"|"matrix": ...}, applied
// first to last) and its optional "motion":
//   {"velocity": [vx,vy,vz]}  constant linear velocity (units/s), the object at "transform" at the
//                             exposure centre t = 0;
//   {"keyframes": [{"time": t, "transform": [...]}, ...]}  times in seconds relative to the exposure
//                             centre, sorted; interpolated by parts (translation and stretch
//                             linearly, rotation by slerp) and resampled to equally spaced Embree
//                             time steps at most 2° of turn apart.
// `exposure` is the shutter time T in seconds (the exposure is [-T/2, T/2]).
Affine parse_transform(const json& list, Params& owner, const std::string& key);
Motion parse_motion(Params& object, float exposure);

}  // namespace sweep
