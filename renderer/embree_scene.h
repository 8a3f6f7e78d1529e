// The Embree side of a scene: static objects as world-space geometry in one top-level BVH, moving
// objects as instances with one transform per time step (Embree's motion blur), and the conversion
// of Embree hits into world-space SurfaceHits. Kept apart from the integrators, as Embree's
// tutorials keep scene conversion apart from the kernel.
#pragma once
#include <vector>

#include <embree3/rtcore.h>

#include "renderer/ray.h"
#include "renderer/scene_object.h"

namespace sweep {

// Sets flush-to-zero and denormals-are-zero for the calling thread, as Embree asks of every thread
// that traces rays (TBB workers too).
void set_embree_thread_flags();
RTCDevice embree_device();  // one process-wide device

class EmbreeScene {
 public:
  EmbreeScene() = default;
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  void build(const std::vector<SceneObject>& objects);
  bool intersect(const Ray& r, SurfaceHit& hit) const;
  // True if something blocks the segment from o along d (unit) up to tmax.
  bool occluded(Vec3 o, Vec3 d, float tmax, float time) const;
  RTCScene handle() const { return scene_; }

 private:
  RTCScene scene_ = nullptr;
  std::vector<RTCScene> prototypes_;
  std::vector<int> geom_to_object_;
  const std::vector<SceneObject>* objects_ = nullptr;
};

}  // namespace sweep
