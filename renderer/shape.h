// Geometry of an object, in its own space. Triangle meshes go to Embree as triangle geometry;
// spheres and discs are analytic user geometry (exact silhouettes, exact light sampling).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "renderer/math.h"
#include "renderer/params.h"

namespace sweep {

struct ShapeSample {
  Vec3 p, n;  // point and unit normal
  float pdf_area = 0;
};

// What a shape says about a hit, in the shape's space.
struct LocalHit {
  Vec3 p, ng, ns;
  Vec2 uv;
};

class Shape {
 public:
  virtual ~Shape() = default;
  virtual std::string type() const = 0;
  // A new Embree geometry (committed) for this shape, to be attached to a scene.
  virtual RTCGeometry make_geometry(RTCDevice device) const = 0;
  // Surface data at a hit given the ray in shape space, its t, and Embree's primID/u/v.
  virtual LocalHit hit_data(Vec3 o, Vec3 d, float t, int prim, float u, float v) const = 0;
  // The same shape with `xf` applied (static objects are baked into world space), or nullptr if
  // this shape cannot represent that transform exactly (then the object is instanced instead).
  virtual std::shared_ptr<Shape> transformed(const Affine& xf) const = 0;
  virtual float area() const = 0;
  // Number of primitives that light sampling chooses between, each with its area.
  virtual int primitive_count() const { return 1; }
  virtual float primitive_area(int prim) const { return area(); }
  // Uniform point on primitive `prim` by area.
  virtual ShapeSample sample_primitive(int prim, Vec2 u) const = 0;
  // Bounding sphere, for scene statistics and environment sampling.
  virtual std::pair<Vec3, float> bounding_sphere() const = 0;
};
using ShapePtr = std::shared_ptr<const Shape>;

struct TriangleMesh final : Shape {
  std::vector<Vec3> positions, normals;  // normals empty or one per position
  std::vector<Vec2> uvs;                 // empty or one per position
  std::vector<uint32_t> indices;         // three per triangle

  std::string type() const override { return "mesh"; }
  // Also fills face_normals_: a hit's geometric normal is read, not recomputed (a cross product
  // and a square root at every hit). Positions are final by then: Embree holds its own copy.
  // Builds run on one thread, before any ray is traced.
  RTCGeometry make_geometry(RTCDevice device) const override;
  LocalHit hit_data(Vec3 o, Vec3 d, float t, int prim, float u, float v) const override;
  std::shared_ptr<Shape> transformed(const Affine& xf) const override;
  float area() const override;
  int primitive_count() const override { return int(indices.size() / 3); }
  float primitive_area(int prim) const override;
  ShapeSample sample_primitive(int prim, Vec2 u) const override;
  std::pair<Vec3, float> bounding_sphere() const override;

 private:
  Vec3 face_normal(int prim) const;
  mutable std::vector<Vec3> face_normals_;  // one per triangle, or empty before make_geometry
};

struct Sphere final : Shape {
  Vec3 center;
  float radius = 1;
  std::string type() const override { return "sphere"; }
  RTCGeometry make_geometry(RTCDevice device) const override;
  LocalHit hit_data(Vec3 o, Vec3 d, float t, int prim, float u, float v) const override;
  std::shared_ptr<Shape> transformed(const Affine& xf) const override;
  float area() const override { return 4 * kPi * radius * radius; }
  ShapeSample sample_primitive(int, Vec2 u) const override;
  std::pair<Vec3, float> bounding_sphere() const override { return {center, radius}; }
};

struct Disc final : Shape {
  Vec3 center, normal{0, 0, 1};
  float radius = 1;
  std::string type() const override { return "disc"; }
  RTCGeometry make_geometry(RTCDevice device) const override;
  LocalHit hit_data(Vec3 o, Vec3 d, float t, int prim, float u, float v) const override;
  std::shared_ptr<Shape> transformed(const Affine& xf) const override;
  float area() const override { return kPi * radius * radius; }
  ShapeSample sample_primitive(int, Vec2 u) const override;
  std::pair<Vec3, float> bounding_sphere() const override { return {center, radius}; }
};

// Shapes from a scene file's "shape" object: obj, mesh, sphere, quad, disc.
ShapePtr make_shape(Params& p);
// A rectangle from a corner and two edge vectors (two triangles, normal = normalize(e1 × e2)).
std::shared_ptr<TriangleMesh> make_quad(Vec3 corner, Vec3 e1, Vec3 e2);
std::shared_ptr<TriangleMesh> load_obj(const std::string& path, const Params& where);

// Ray/sphere intersection in float with Haines et al.'s (Ray Tracing Gems ch. 7) stable form.
// Returns the nearest t in (tmin, tmax) or nullopt.
std::optional<float> intersect_sphere(Vec3 o, Vec3 d, Vec3 c, float r, float tmin, float tmax);

}  // namespace sweep
