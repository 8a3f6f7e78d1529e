// Rays and surface hits in world space.
#pragma once
#include "renderer/math.h"

namespace sweep {

struct Ray {
  Vec3 o, d;
  float tmax = std::numeric_limits<float>::infinity();
  float time = 0.5f;  // normalised exposure time in [0, 1], as Embree takes it
};

// Embree asserts (aborts) on a ray it cannot trace: a non-finite origin or direction, or an origin
// beyond about 1.8e18. Scene values that are each valid can combine into one (an aperture of 1e30 m,
// a chain of large transforms): the scene loader refuses a camera whose rays are such, and the
// tracer lets any other such ray miss.
inline bool ray_traceable(Vec3 o, Vec3 d) {
  constexpr float kMax = 1e18f;
  return std::abs(o.x) < kMax && std::abs(o.y) < kMax && std::abs(o.z) < kMax && std::isfinite(d.x) && std::isfinite(d.y) &&
         std::isfinite(d.z);
}

struct SurfaceHit {
  float t = 0;
  Vec3 p;        // world position
  Vec3 ng;       // geometric normal, unit, as the surface is oriented (not flipped to the ray)
  Vec3 ns;       // shading normal, unit, same hemisphere as ng
  Vec2 uv;
  int object = -1;
  int prim = 0;
};

// Offsets a ray origin off a surface along the geometric normal, on the side of `w`, by a margin
// proportional to the coordinates' magnitude (float spacing grows with it).
inline Vec3 offset_ray_origin(Vec3 p, Vec3 ng, Vec3 w) {
  float eps = 2e-4f * std::max(1.f, max_abs_component(p));
  return p + ng * (dot(ng, w) > 0 ? eps : -eps);
}

}  // namespace sweep
