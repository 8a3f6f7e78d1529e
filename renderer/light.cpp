#include "renderer/light.h"

#include "renderer/image_io.h"
#include "renderer/rgb2spec_refine.h"
#include "renderer/rgb_to_spectrum.h"
#include "renderer/sampling.h"
#include "renderer/base/texture.h"

namespace sweep {
namespace {

// A two-triangle mesh that is a parallelogram (the layout make_quad builds): sampled as one
// uniform (u, v) patch, which skips the triangle choice and the triangle warp on every light sample.
struct Parallelogram {
  Vec3 corner, e1, e2, n;
  float area;
};

std::optional<Parallelogram> as_parallelogram(const Shape& s) {
  auto* m = dynamic_cast<const TriangleMesh*>(&s);
  if (!m || m->positions.size() != 4 || m->indices != std::vector<uint32_t>{0, 1, 2, 0, 2, 3}) return std::nullopt;
  const auto& p = m->positions;
  Vec3 e1 = p[1] - p[0], e2 = p[3] - p[0], c = cross(e1, e2);
  float area = length(c);
  Vec3 gap = p[2] - (p[0] + e1 + e2);
  if (area == 0 || dot(gap, gap) > 1e-12f * (dot(e1, e1) + dot(e2, e2))) return std::nullopt;
  return Parallelogram{p[0], e1, e2, c / area, area};  // cross(e1, e2): both triangles' orientation
}

// An emissive object. Spheres are sampled by the cone of directions they subtend (far less noise
// for small emitters such as the point-source scenes); other shapes by area, a primitive chosen in
// proportion to its object-space area. Moving emitters are sampled where they are at the ray time.
class AreaLight final : public Light {
 public:
  explicit AreaLight(const SceneObject& o) : o_(o) {
    std::vector<float> areas(o.shape->primitive_count());
    for (size_t i = 0; i < areas.size(); ++i) areas[i] = o.shape->primitive_area(int(i));
    prims_ = Distribution1D(areas);
    sphere_ = dynamic_cast<const Sphere*>(o.shape.get());
    quad_ = as_parallelogram(*o.shape);
  }

  std::optional<LightSample> sample(Vec3 ref, float time, Vec2 u, const SampledWavelengths& w) const override {
    // The still rectangle (every Cornell room's light) inline; the other cases out of line, so
    // that their registers and stack do not weigh on this one (measured: 139 instructions a call
    // with everything in one body).
    if (sphere_) return sample_sphere_or_area(ref, time, u, w);
    if (!quad_ || o_.instanced) return sample_area(ref, time, u, w);
    return towards(ref, quad_->corner + quad_->e1 * u.x + quad_->e2 * u.y, quad_->n, 1 / quad_->area, w);
  }

  float pdf_hit(Vec3 ref, const SurfaceHit& h, float time) const override {
    Vec3 d = h.p - ref;
    float d2 = dot(d, d);
    if (sphere_) {
      auto [c, r] = world_sphere(time);
      Vec3 dc = c - ref;
      float dc2 = dot(dc, dc);
      if (dc2 > r * r * 1.0001f) return 1 / (2 * kPi * (1 - safe_sqrt(1 - r * r / dc2)));
    }
    float cos_l = std::abs(dot(h.ng, d)) / std::sqrt(d2);
    if (cos_l == 0) return 0;
    float area = o_.shape->primitive_area(h.prim);
    if (o_.instanced) {
      Affine xf = o_.motion.at(time);
      ShapeSample any = o_.shape->sample_primitive(h.prim, {0.5f, 0.5f});
      area *= length(xf.normal(any.n));  // cofactor length = area scale for this primitive's plane
    }
    return prims_.pmf(h.prim) / area * d2 / cos_l;
  }

  SampledSpectrum emitted(const SurfaceHit& h, Vec3 dir, const SampledWavelengths& w) const override {
    return radiance(h.ng, -dir, w);
  }

  float power() const override { return o_.emission->max_value() * o_.shape->area() * kPi * (o_.two_sided_emission ? 2 : 1); }
  json describe() const override { return {{"type", "area"}, {"object", o_.name}}; }

 private:
  // The light sample at point p (normal n) of area density pdf_area, seen from ref.
  std::optional<LightSample> towards(Vec3 ref, Vec3 p, Vec3 n, float pdf_area, const SampledWavelengths& w) const {
    Vec3 d = p - ref;
    float d2 = dot(d, d);
    if (d2 == 0) return std::nullopt;
    float dist = std::sqrt(d2);
    Vec3 wi = d / dist;
    float cos_l = std::abs(dot(n, wi));
    if (cos_l == 0) return std::nullopt;
    LightSample s{radiance(n, -wi, w), wi, dist, pdf_area * d2 / cos_l};
    if (s.L.is_black()) return std::nullopt;
    return s;
  }

  // A sphere seen from outside: a direction in the cone it subtends. From inside (or on it), by area.
  [[gnu::noinline]] std::optional<LightSample> sample_sphere_or_area(Vec3 ref, float time, Vec2 u, const SampledWavelengths& w) const {
    auto [c, r] = world_sphere(time);
    Vec3 dc = c - ref;
    float d2 = dot(dc, dc);
    if (!(d2 > r * r * 1.0001f)) return sample_area(ref, time, u, w);
    float sin2 = r * r / d2, cos_max = safe_sqrt(1 - sin2);
    Frame f(normalize(dc));
    Vec3 wi = f.to_world(sample_uniform_cone(u, cos_max));
    auto t = intersect_sphere(ref, wi, c, r, 0, std::numeric_limits<float>::infinity());
    // Rounding can make a grazing direction miss: take the tangent point's distance then.
    float dist = t ? *t : std::sqrt(std::max(0.f, d2 - r * r));
    Vec3 p = ref + wi * dist, n = normalize(p - c);
    LightSample s{radiance(n, -wi, w), wi, dist, 1 / (2 * kPi * (1 - cos_max))};
    if (s.L.is_black()) return std::nullopt;
    return s;
  }

  // By area: a primitive in proportion to its area (pmf × pdf_area is 1/area, as pdf_hit() has
  // it), moved to where the object is at `time`.
  [[gnu::noinline]] std::optional<LightSample> sample_area(Vec3 ref, float time, Vec2 u, const SampledWavelengths& w) const {
    float pmf = 1;
    ShapeSample ss;
    if (quad_) {
      ss = {quad_->corner + quad_->e1 * u.x + quad_->e2 * u.y, quad_->n, 1 / quad_->area};
    } else {
      float ur;
      int prim = prims_.sample_discrete(u.x, &pmf, &ur);
      ss = o_.shape->sample_primitive(prim, {ur, u.y});
    }
    Vec3 p = ss.p, n = ss.n;
    float area_scale = 1;
    if (o_.instanced) {
      Affine xf = o_.motion.at(time);
      Vec3 nw = xf.normal(n);
      // The cofactor matrix maps n to det(M)·M^{-T}n, whose length is the local area scale.
      area_scale = length(nw);
      p = xf.point(p);
      n = normalize(nw);
    }
    return towards(ref, p, n, pmf * ss.pdf_area / area_scale, w);
  }

  // Radiance leaving a surface point with normal n in direction wo.
  SampledSpectrum radiance(Vec3 n, Vec3 wo, const SampledWavelengths& w) const {
    if (!o_.two_sided_emission && dot(n, wo) <= 0) return SampledSpectrum(0.f);
    return o_.emission->sample(w);
  }
  std::pair<Vec3, float> world_sphere(float time) const {
    if (!o_.instanced) return {sphere_->center, sphere_->radius};
    Affine xf = o_.motion.at(time);
    return {xf.point(sphere_->center), sphere_->radius * std::cbrt(std::abs(xf.determinant3()))};
  }

  const SceneObject& o_;
  Distribution1D prims_;
  const Sphere* sphere_ = nullptr;
  std::optional<Parallelogram> quad_;
};

// Uniform radiance from every direction; sampled uniformly over the sphere.
class UniformEnvironment final : public Light {
 public:
  UniformEnvironment(SpectrumPtr L, float radius) : L_(std::move(L)), radius_(radius) {}
  std::optional<LightSample> sample(Vec3, float, Vec2 u, const SampledWavelengths& w) const override {
    Vec3 d = sample_uniform_sphere(u);
    return LightSample{L_->sample(w), d, std::numeric_limits<float>::infinity(), uniform_sphere_pdf()};
  }
  bool is_environment() const override { return true; }
  // Its radiance is the same from every direction, so the integrand of direct light is f·cos
  // times visibility: cosine-weighted sampling of a diffuse BSDF is exact for an unoccluded
  // surface (zero variance), and a glossy BSDF's own sampling beats a uniform sphere too. Light
  // sampling would only add variance through MIS and cost a shadow ray (issue #17: the textured
  // plane's lighting noise went, at 2 rays a sample instead of 2.5).
  bool light_sampled() const override { return false; }
  SampledSpectrum environment(Vec3, const SampledWavelengths& w) const override { return L_->sample(w); }
  float pdf_environment(Vec3) const override { return uniform_sphere_pdf(); }
  float power() const override { return L_->max_value() * 4 * kPi * kPi * radius_ * radius_; }
  json describe() const override { return {{"type", "environment"}}; }

 private:
  SpectrumPtr L_;
  float radius_;
};

// An equirectangular (latitude-longitude) map, +y up; u runs with the azimuth from -z towards +x.
// Each pixel's linear sRGB is upsampled to an illuminant spectrum once at load; the map is sampled
// in proportion to luminance × sin θ, so the solid-angle pdf is p(u,v) / (2π² sin θ).
class ImageEnvironment final : public Light {
 public:
  ImageEnvironment(const Image& img, float scale, float radius) : w_(img.width), h_(img.height), radius_(radius) {
    int nc = img.nchannels();
    std::vector<float> lum(size_t(w_) * h_);
    px_.resize(size_t(w_) * h_);
    std::vector<Vec3> bounded(px_.size(), Vec3{0, 0, 0});
    for (int y = 0; y < h_; ++y) {
      float sin_t = std::sin(kPi * (y + 0.5f) / h_);
      for (int x = 0; x < w_; ++x) {
        Vec3 rgb = nc >= 3 ? Vec3{img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)} : Vec3{img.at(x, y, 0), img.at(x, y, 0), img.at(x, y, 0)};
        rgb = rgb * scale;
        for (int k = 0; k < 3; ++k) rgb[k] = std::isfinite(rgb[k]) ? std::max(0.f, rgb[k]) : 0.f;
        float m = std::max({rgb.x, rgb.y, rgb.z});
        Pixel& p = px_[size_t(y) * w_ + x];
        p.scale = 2 * m;
        if (m > 0) bounded[size_t(y) * w_ + x] = rgb / p.scale;
        lum[size_t(y) * w_ + x] = (0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z) * sin_t;
        max_ = std::max(max_, m);
      }
    }
    // Each distinct pixel value fitted exactly once (renderer/rgb2spec_refine.h).
    std::vector<SigmoidPolynomial> polys = rgb_to_sigmoid_many(bounded);
    for (size_t i = 0; i < px_.size(); ++i)
      if (px_[i].scale > 0) px_[i].poly = polys[i];
    dist_ = Distribution2D(lum, w_, h_);
    d65_ = make_d65(1);
  }
  std::optional<LightSample> sample(Vec3, float, Vec2 u, const SampledWavelengths& w) const override {
    float pdf_uv;
    int cx, cy;
    Vec2 uv = dist_.sample(u, &pdf_uv, &cx, &cy);
    float theta = uv.y * kPi, phi = (uv.x - 0.5f) * 2 * kPi, st = std::sin(theta);
    if (pdf_uv == 0 || st == 0) return std::nullopt;
    Vec3 d{st * std::sin(phi), std::cos(theta), -st * std::cos(phi)};
    // The radiance of the cell the distribution chose (recomputing it from uv can round into a
    // neighbour whose radiance would not match pdf_uv).
    return LightSample{radiance(cx, cy, w), d, std::numeric_limits<float>::infinity(), pdf_uv / (2 * kPi * kPi * st)};
  }
  bool is_environment() const override { return true; }
  SampledSpectrum environment(Vec3 d, const SampledWavelengths& w) const override {
    Vec2 uv = dir_to_uv(d);
    return radiance(std::min(int(uv.x * w_), w_ - 1), std::min(int(uv.y * h_), h_ - 1), w);
  }
  float pdf_environment(Vec3 d) const override {
    Vec2 uv = dir_to_uv(d);
    float st = std::sin(uv.y * kPi);
    return st > 0 ? dist_.pdf(uv) / (2 * kPi * kPi * st) : 0.f;
  }
  float power() const override { return max_ * 4 * kPi * kPi * radius_ * radius_; }
  json describe() const override { return {{"type", "environment_map"}, {"width", w_}, {"height", h_}}; }

 private:
  struct Pixel {
    SigmoidPolynomial poly{0, 0, -std::numeric_limits<float>::infinity()};
    float scale = 0;
  };
  static Vec2 dir_to_uv(Vec3 d) {
    float phi = std::atan2(d.x, -d.z);
    return {std::clamp(0.5f + phi * kInv2Pi, 0.f, kOneMinusEpsilon), std::clamp(std::acos(std::clamp(d.y, -1.f, 1.f)) * kInvPi, 0.f, kOneMinusEpsilon)};
  }
  SampledSpectrum radiance(int x, int y, const SampledWavelengths& w) const {
    const Pixel& p = px_[size_t(y) * w_ + x];
    SampledSpectrum s = d65_->sample(w);  // one call for the four wavelengths
    for (int i = 0; i < kNumWavelengths; ++i) s[i] *= p.scale * p.poly(w.lambda[i]);
    return s;
  }
  int w_, h_;
  float radius_, max_ = 0;
  std::vector<Pixel> px_;
  Distribution2D dist_;
  SpectrumPtr d65_;
};

}  // namespace

std::unique_ptr<Light> make_area_light(const SceneObject& o) { return std::make_unique<AreaLight>(o); }

std::unique_ptr<Light> make_environment_light(Params& p, float radius) {
  std::string type = p.get_enum("type", {"environment", "environment_map"});
  std::unique_ptr<Light> l;
  if (type == "environment") {
    l = std::make_unique<UniformEnvironment>(parse_spectrum(p, "radiance", SpectrumKind::Illuminant), radius);
  } else {
    Image img = read_scene_image(p, "file");
    l = std::make_unique<ImageEnvironment>(img, p.get_float("scale", 1.0, Range::non_negative()), radius);
  }
  p.check_unused();
  return l;
}

}  // namespace sweep
