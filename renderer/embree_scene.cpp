#include "renderer/embree_scene.h"

#include <cmath>

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <mutex>
#include <new>
#include <stdexcept>
#include <string>

namespace sweep {

void set_embree_thread_flags() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

namespace {

// A scene build runs Embree's TBB tasks: an exception thrown from the error callback in the middle
// of one unwinds through Embree's own frames and destroys a task group that was never waited for,
// and TBB then calls std::terminate (an address-space limit just big enough to start the process
// ended in "terminate called without an active exception", exit 134). During a commit the callback
// only records the error; commit() throws it once Embree has returned and cleaned up.
struct DeferredError {
  bool active = false;
  RTCError code = RTC_ERROR_NONE;
  std::string message;
};
thread_local DeferredError deferred;

[[noreturn]] void throw_embree_error(RTCError code, const std::string& message) {
  // Out of memory is the input's size (a mesh too big for the memory there is): the CLI's
  // one-line exit-2 "not enough memory" path, like any other failed allocation.
  if (code == RTC_ERROR_OUT_OF_MEMORY) throw std::bad_alloc();
  // Embree's worker threads could not be started (no room for their stacks under an address-space
  // limit): the same shortage, though Embree reports it as an unknown error with this text.
  if (message.find("pthread_create has failed") != std::string::npos) throw std::bad_alloc();
  throw std::runtime_error("Embree: " + message);
}

// Commits `scene`; on failure throws, leaving *scene null. A scene whose build failed is never
// released: rtcReleaseScene on it runs into the same broken task state and terminates, so it is
// leaked (once, on a path that ends the command with "not enough memory").
void commit(RTCScene* scene) {
  deferred = DeferredError{true, RTC_ERROR_NONE, ""};
  rtcCommitScene(*scene);
  DeferredError e = deferred;
  deferred = DeferredError{};
  if (e.code == RTC_ERROR_NONE) return;
  *scene = nullptr;
  throw_embree_error(e.code, e.message);
}

}  // namespace

RTCDevice embree_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) {
      // Under a memory limit (ulimit -v ~0.5 GiB) the device's first arenas cannot be mapped: that
      // is the machine's memory, reported as such (exit 2, "not enough memory"), not a bug.
      // (rtcGetDeviceError clears the code it returns, so it is read once.)
      RTCError code = rtcGetDeviceError(nullptr);
      if (code == RTC_ERROR_OUT_OF_MEMORY) throw std::bad_alloc();
      throw std::runtime_error("cannot create the Embree device (error " + std::to_string(int(code)) + ")");
    }
    rtcSetDeviceErrorFunction(d, [](void*, RTCError code, const char* str) {
      if (code == RTC_ERROR_NONE) return;
      const std::string message = str ? str : "error";
      if (!deferred.active) throw_embree_error(code, message);
      if (deferred.code == RTC_ERROR_NONE) deferred.code = code, deferred.message = message;  // the first error
    }, nullptr);
    return d;
  }();
  return device;
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  for (auto s : prototypes_) rtcReleaseScene(s);
}

void EmbreeScene::build(const std::vector<SceneObject>& objects) {
  objects_ = &objects;
  RTCDevice dev = embree_device();
  scene_ = rtcNewScene(dev);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  for (const auto& o : objects) {
    RTCGeometry g;
    if (!o.instanced) {
      g = o.shape->make_geometry(dev);
    } else {
      RTCScene proto = rtcNewScene(dev);
      RTCGeometry sg = o.shape->make_geometry(dev);
      rtcAttachGeometry(proto, sg);
      rtcReleaseGeometry(sg);
      commit(&proto);
      prototypes_.push_back(proto);
      g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(g, proto);
      const auto& steps = o.motion.steps();
      rtcSetGeometryTimeStepCount(g, unsigned(steps.size()));
      for (size_t i = 0; i < steps.size(); ++i)
        rtcSetGeometryTransform(g, unsigned(i), RTC_FORMAT_FLOAT3X4_ROW_MAJOR, steps[i].m.data());
      rtcCommitGeometry(g);
    }
    unsigned id = rtcAttachGeometry(scene_, g);
    rtcReleaseGeometry(g);
    if (geom_to_object_.size() <= id) geom_to_object_.resize(id + 1, -1);
    geom_to_object_[id] = o.index;
  }
  commit(&scene_);
}

bool EmbreeScene::intersect(const Ray& r, SurfaceHit& h) const {
  // Every ray passes here: one Embree cannot trace misses instead of aborting it (ray.h).
  if (!ray_traceable(r.o, r.d)) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = r.o.x;
  rh.ray.org_y = r.o.y;
  rh.ray.org_z = r.o.z;
  rh.ray.dir_x = r.d.x;
  rh.ray.dir_y = r.d.y;
  rh.ray.dir_z = r.d.z;
  rh.ray.tnear = 0;
  rh.ray.tfar = r.tmax;
  rh.ray.time = r.time;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  unsigned top = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
  const SceneObject& o = (*objects_)[geom_to_object_[top]];
  h.t = rh.ray.tfar;
  h.object = o.index;
  h.prim = int(rh.hit.primID);
  if (!o.instanced) {
    LocalHit l = o.shape->hit_data(r.o, r.d, h.t, h.prim, rh.hit.u, rh.hit.v);
    h.p = l.p;
    h.ng = l.ng;
    h.ns = l.ns;
    h.uv = l.uv;
  } else {
    Affine xf = o.motion.at(r.time), inv = xf.inverse();
    LocalHit l = o.shape->hit_data(inv.point(r.o), inv.vector(r.d), h.t, h.prim, rh.hit.u, rh.hit.v);
    h.p = xf.point(l.p);
    h.ng = normalize(xf.normal(l.ng));
    h.ns = normalize(xf.normal(l.ns));
    h.uv = l.uv;
  }
  return true;
}

bool EmbreeScene::occluded(Vec3 o, Vec3 d, float tmax, float time) const {
  if (!ray_traceable(o, d)) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  ray.org_x = o.x;
  ray.org_y = o.y;
  ray.org_z = o.z;
  ray.dir_x = d.x;
  ray.dir_y = d.y;
  ray.dir_z = d.z;
  ray.tnear = 0;
  ray.tfar = tmax;
  ray.time = time;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(scene_, &ctx, &ray);
  return ray.tfar < 0;
}

}  // namespace sweep
