#include "renderer/shape.h"

#include <cstring>

#include "renderer/sampling.h"

namespace sweep {

// ---------------------------------------------------------------- triangle meshes

RTCGeometry TriangleMesh::make_geometry(RTCDevice device) const {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree reads 16 bytes at the last vertex: the shared buffer has one float of padding.
  float* vb = (float*)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                              positions.size());
  std::memcpy(vb, positions.data(), positions.size() * sizeof(Vec3));
  uint32_t* ib = (uint32_t*)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                    3 * sizeof(uint32_t), indices.size() / 3);
  std::memcpy(ib, indices.data(), indices.size() * sizeof(uint32_t));
  rtcCommitGeometry(g);
  face_normals_.resize(indices.size() / 3);
  for (size_t k = 0; k < face_normals_.size(); ++k) face_normals_[k] = face_normal(int(k));
  return g;
}

Vec3 TriangleMesh::face_normal(int prim) const {
  const Vec3 &p0 = positions[indices[3 * prim]], &p1 = positions[indices[3 * prim + 1]],
             &p2 = positions[indices[3 * prim + 2]];
  return normalize(cross(p1 - p0, p2 - p0));
}

LocalHit TriangleMesh::hit_data(Vec3 o, Vec3 d, float t, int prim, float u, float v) const {
  uint32_t i0 = indices[3 * prim], i1 = indices[3 * prim + 1], i2 = indices[3 * prim + 2];
  const Vec3 &p0 = positions[i0], &p1 = positions[i1], &p2 = positions[i2];
  LocalHit h;
  float w = 1 - u - v;
  h.p = p0 * w + p1 * u + p2 * v;  // barycentric position is more accurate than o + t d
  h.ng = size_t(prim) < face_normals_.size() ? face_normals_[prim] : face_normal(prim);
  if (!normals.empty()) {
    Vec3 n = normals[i0] * w + normals[i1] * u + normals[i2] * v;
    float l = length(n);
    h.ns = l > 0 ? face_forward(n / l, h.ng) : h.ng;
  } else {
    h.ns = h.ng;
  }
  h.uv = uvs.empty() ? Vec2{u, v} : uvs[i0] * w + uvs[i1] * u + uvs[i2] * v;
  return h;
}

std::shared_ptr<Shape> TriangleMesh::transformed(const Affine& xf) const {
  auto m = std::make_shared<TriangleMesh>(*this);
  m->face_normals_.clear();  // the copy's positions move: its own build fills them again
  for (auto& p : m->positions) p = xf.point(p);
  for (auto& n : m->normals) n = normalize(xf.normal(n));
  if (xf.determinant3() < 0) {
    // A mirroring transform flips the winding; keep normals pointing the way the file meant.
    for (size_t i = 0; i < m->indices.size(); i += 3) std::swap(m->indices[i + 1], m->indices[i + 2]);
  }
  return m;
}

float TriangleMesh::primitive_area(int prim) const {
  const Vec3 &p0 = positions[indices[3 * prim]], &p1 = positions[indices[3 * prim + 1]],
             &p2 = positions[indices[3 * prim + 2]];
  return 0.5f * length(cross(p1 - p0, p2 - p0));
}

float TriangleMesh::area() const {
  double a = 0;
  for (int i = 0; i < primitive_count(); ++i) a += primitive_area(i);
  return float(a);
}

ShapeSample TriangleMesh::sample_primitive(int prim, Vec2 u) const {
  const Vec3 &p0 = positions[indices[3 * prim]], &p1 = positions[indices[3 * prim + 1]],
             &p2 = positions[indices[3 * prim + 2]];
  Vec2 b = sample_uniform_triangle(u);
  ShapeSample s;
  s.p = p0 * b.x + p1 * b.y + p2 * (1 - b.x - b.y);
  Vec3 c = cross(p1 - p0, p2 - p0);
  float l = length(c);
  s.n = c / l;
  s.pdf_area = 2 / l;
  return s;
}

std::pair<Vec3, float> TriangleMesh::bounding_sphere() const {
  Vec3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (auto& p : positions)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  Vec3 c = (lo + hi) * 0.5f;
  return {c, length(hi - c)};
}

std::shared_ptr<TriangleMesh> make_quad(Vec3 corner, Vec3 e1, Vec3 e2) {
  auto m = std::make_shared<TriangleMesh>();
  m->positions = {corner, corner + e1, corner + e1 + e2, corner + e2};
  m->uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m->indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// ---------------------------------------------------------------- analytic user geometry

std::optional<float> intersect_sphere(Vec3 o, Vec3 d, Vec3 c, float r, float tmin, float tmax) {
  Vec3 f = o - c;
  float a = dot(d, d);
  float b = -dot(f, d);
  // Discriminant from the perpendicular distance (stable for far or grazing rays).
  Vec3 perp = f + d * (b / a);
  float disc = r * r - dot(perp, perp);
  if (disc < 0) return std::nullopt;
  float sq = std::sqrt(a * disc);
  float q = b + std::copysign(sq, b);
  float c0 = dot(f, f) - r * r;
  float t0 = c0 / q, t1 = q / a;
  if (q == 0) t0 = t1 = 0;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tmin && t0 < tmax) return t0;
  if (t1 > tmin && t1 < tmax) return t1;
  return std::nullopt;
}

namespace {

template <class S>
void set_user_bounds(const RTCBoundsFunctionArguments* args) {
  const S* s = (const S*)args->geometryUserPtr;
  auto [c, r] = s->bounding_sphere();
  RTCBounds* b = args->bounds_o;
  b->lower_x = c.x - r;
  b->lower_y = c.y - r;
  b->lower_z = c.z - r;
  b->upper_x = c.x + r;
  b->upper_y = c.y + r;
  b->upper_z = c.z + r;
}

void report_hit(const RTCIntersectFunctionNArguments* args, RTCRayHit* rh, float t, Vec3 ng) {
  rh->ray.tfar = t;
  rh->hit.Ng_x = ng.x;
  rh->hit.Ng_y = ng.y;
  rh->hit.Ng_z = ng.z;
  rh->hit.u = 0;
  rh->hit.v = 0;
  rh->hit.primID = args->primID;
  rh->hit.geomID = args->geomID;
  for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l) rh->hit.instID[l] = args->context->instID[l];
}

std::optional<float> disc_t(const Disc* s, Vec3 o, Vec3 d, float tmin, float tmax) {
  float dn = dot(d, s->normal);
  if (dn == 0) return std::nullopt;
  float t = dot(s->center - o, s->normal) / dn;
  if (!(t > tmin && t < tmax)) return std::nullopt;
  Vec3 q = o + d * t - s->center;
  if (dot(q, q) > s->radius * s->radius) return std::nullopt;
  return t;
}

// Only rtcIntersect1/rtcOccluded1 are used, so every call carries a single ray (N == 1).
template <class S>
void user_intersect(const RTCIntersectFunctionNArguments* args) {
  if (!args->valid[0]) return;
  auto* rh = (RTCRayHit*)args->rayhit;
  const S* s = (const S*)args->geometryUserPtr;
  Vec3 o{rh->ray.org_x, rh->ray.org_y, rh->ray.org_z}, d{rh->ray.dir_x, rh->ray.dir_y, rh->ray.dir_z};
  if constexpr (std::is_same_v<S, Sphere>) {
    if (auto t = intersect_sphere(o, d, s->center, s->radius, rh->ray.tnear, rh->ray.tfar))
      report_hit(args, rh, *t, o + d * *t - s->center);
  } else {
    if (auto t = disc_t(s, o, d, rh->ray.tnear, rh->ray.tfar)) report_hit(args, rh, *t, s->normal);
  }
}

template <class S>
void user_occluded(const RTCOccludedFunctionNArguments* args) {
  if (!args->valid[0]) return;
  auto* r = (RTCRay*)args->ray;
  const S* s = (const S*)args->geometryUserPtr;
  Vec3 o{r->org_x, r->org_y, r->org_z}, d{r->dir_x, r->dir_y, r->dir_z};
  bool hit;
  if constexpr (std::is_same_v<S, Sphere>) hit = bool(intersect_sphere(o, d, s->center, s->radius, r->tnear, r->tfar));
  else hit = bool(disc_t(s, o, d, r->tnear, r->tfar));
  if (hit) r->tfar = -std::numeric_limits<float>::infinity();
}

template <class S>
RTCGeometry make_user_geometry(RTCDevice device, const S* s) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(g, 1);
  rtcSetGeometryUserData(g, (void*)s);
  rtcSetGeometryBoundsFunction(g, &set_user_bounds<S>, nullptr);
  rtcSetGeometryIntersectFunction(g, &user_intersect<S>);
  rtcSetGeometryOccludedFunction(g, &user_occluded<S>);
  rtcCommitGeometry(g);
  return g;
}

// A transform is a similarity (rotation, uniform scale, translation) if its columns are orthogonal
// with equal lengths; spheres and discs stay spheres and discs only under those.
bool similarity_scale(const Affine& xf, float* scale) {
  Vec3 c0{xf.m[0], xf.m[4], xf.m[8]}, c1{xf.m[1], xf.m[5], xf.m[9]}, c2{xf.m[2], xf.m[6], xf.m[10]};
  float l0 = length(c0), l1 = length(c1), l2 = length(c2);
  const float tol = 1e-5f * std::max({l0, l1, l2});
  if (std::abs(l0 - l1) > tol || std::abs(l0 - l2) > tol) return false;
  if (std::abs(dot(c0, c1)) > tol * l0 || std::abs(dot(c0, c2)) > tol * l0 || std::abs(dot(c1, c2)) > tol * l0)
    return false;
  *scale = l0;
  return true;
}

}  // namespace

RTCGeometry Sphere::make_geometry(RTCDevice device) const { return make_user_geometry(device, this); }

LocalHit Sphere::hit_data(Vec3 o, Vec3 d, float t, int, float, float) const {
  LocalHit h;
  Vec3 n = normalize(o + d * t - center);
  h.p = center + n * radius;  // reprojected onto the surface
  h.ng = h.ns = n;
  float phi = std::atan2(n.y, n.x);
  if (phi < 0) phi += 2 * kPi;
  h.uv = {phi * kInv2Pi, std::acos(std::clamp(n.z, -1.f, 1.f)) * kInvPi};
  return h;
}

std::shared_ptr<Shape> Sphere::transformed(const Affine& xf) const {
  float s;
  if (!similarity_scale(xf, &s)) return nullptr;
  auto r = std::make_shared<Sphere>();
  r->center = xf.point(center);
  r->radius = radius * s;
  return r;
}

ShapeSample Sphere::sample_primitive(int, Vec2 u) const {
  Vec3 n = sample_uniform_sphere(u);
  return {center + n * radius, n, 1 / area()};
}

RTCGeometry Disc::make_geometry(RTCDevice device) const { return make_user_geometry(device, this); }

LocalHit Disc::hit_data(Vec3 o, Vec3 d, float t, int, float, float) const {
  LocalHit h;
  Vec3 q = o + d * t - center;
  Frame f(normal);
  Vec3 l = f.to_local(q);
  h.p = center + f.to_world({l.x, l.y, 0});
  h.ng = h.ns = normal;
  h.uv = {0.5f + 0.5f * l.x / radius, 0.5f + 0.5f * l.y / radius};
  return h;
}

std::shared_ptr<Shape> Disc::transformed(const Affine& xf) const {
  float s;
  if (!similarity_scale(xf, &s)) return nullptr;
  auto r = std::make_shared<Disc>();
  r->center = xf.point(center);
  r->normal = normalize(xf.normal(normal));
  r->radius = radius * s;
  return r;
}

ShapeSample Disc::sample_primitive(int, Vec2 u) const {
  Vec2 p = sample_disk_concentric(u);
  Frame f(normal);
  return {center + f.to_world({p.x * radius, p.y * radius, 0}), normal, 1 / area()};
}

}  // namespace sweep
