// Cameras "focus_sweep" and "thin_lens": a thin lens whose sensor moves along the optical axis during
// the exposure [-T/2, T/2] (docs/camera-model.md is the specification). "thin_lens" is the
// special case of a zero sweep; both share this one implementation.
//
//   lens:   "focal_length", "fov" | "sensor_width", "aperture_radius" | "aperture_diameter" | "f_number",
//           "bokeh" (camera/lens_geometry.h)
//   focus:  thin_lens: "focus_distance" (m, default 1)
//           focus_sweep: "focus_near" + "focus_far" (m; the sweep runs from far at -T/2 to near at
//           +T/2, "focus_far" may be "infinity"), or "focus_distance" + "sensor_travel" (m, the sensor
//           moves away from the lens by that much over the exposure, its travel centred on the
//           sensor distance that focuses focus_distance; the diopter centre D_c, the mean of the
//           end diopters, is then slightly off 1/focus_distance, e.g. 0.9925 D for 1 m, 50 mm and
//           2 mm of travel, and s is measured from D_c)
//   "sweep": "diopter_linear" (default: 1/z_f(t) = D_c + δ·t) | "sensor_linear" (v(t) = v_c + ν·t)
//   "magnification": "compensated" (default: pixel = normalised coordinate × v_ref/p, no breathing)
//                  | "physical" (pixel = sensor coordinate / p: the image breathes by v(t)/v_ref, and
//                    irradiance falls as (v_ref/v(t))², which the sample weight carries)
//   "exposure": T seconds (default 1), "shutter": "box"
//   "aimed_sampling": focus_sweep only, true (default) | false: draw lens and time jointly for what
//                  each pixel's central ray sees (aim(), camera/lens_time_aim.h), for bokehs with
//                  chord integrals (disc, bowl, clipped_bowl); false draws them independently
//
// The paper's dictionary (compensated, diopter-linear): A = v_ref·D/p pixels, w = δ, S = δ·T, and per
// point s = 1/z − D_c, m = (v_ref/p)·V/z. dictionary() and point_dictionary() return them.
//
// Ray generation: for film point x_px, time t and unit-disc lens sample p from the bokeh, the pinhole
// direction d = (x_n, y_n, 1) meets the plane in focus at P = d·z_f(t); the ray leaves O = R·p on the
// lens towards P. Written as direction ∝ d − O·(1/z_f), it needs no special case for focus at or
// beyond infinity. Lens y is flipped so that a bokeh image reads as it appears on the image (rows
// down), the convention of the analytic PSF generator.
#include <cmath>

#include "camera/lens_geometry.h"
#include "camera/lens_time_aim.h"

namespace sweep {
namespace {

enum class SweepLaw { DiopterLinear, SensorLinear };

// The largest E[weight²] (camera/lens_time_aim.h) at which a pixel is still aimed (see aim()).
constexpr double kMaxWeightMoment = 1.5;

class SweptThinLens final : public Camera {
 public:
  SweptThinLens(Params& p, const FilmGeometry& film, bool sweeping) : sweeping_(sweeping) {
    c2w_ = parse_camera_to_world(p);
    w2c_ = c2w_.inverse();
    g_ = parse_lens_geometry(p, film, true);
    T_ = parse_exposure(p);
    law_ = sweeping && p.get_enum("sweep", {"diopter_linear", "sensor_linear"}, "diopter_linear") == "sensor_linear"
               ? SweepLaw::SensorLinear
               : SweepLaw::DiopterLinear;
    physical_ = sweeping && p.get_enum("magnification", {"compensated", "physical"}, "compensated") == "physical";
    aimed_ = sweeping && p.get_bool("aimed_sampling", true);
    const double f = g_.focal_length;
    auto diopters_of = [&](const std::string& key) -> double {
      if (p.has(key) && p.get_json(key).is_string()) {
        if (p.get_string(key) != "infinity") p.fail(key, "expected metres or \"infinity\"");
        return 0.0;
      }
      return 1.0 / p.get_number(key, {}, Range::positive());
    };
    double d_near, d_far;
    if (!sweeping) {
      d_near = d_far = 1.0 / p.get_number("focus_distance", 1.0, Range::positive());
    } else if (p.has("sensor_travel")) {
      if (f == 0) p.fail("sensor_travel", "needs focal_length");
      if (p.has("focus_near") || p.has("focus_far")) p.fail("sensor_travel", "give the sweep by focus_near/focus_far or by sensor_travel, not both");
      double zc = p.get_number("focus_distance", {}, Range::positive());
      double travel = p.get_number("sensor_travel", {}, Range::non_negative());
      double vc = 1 / (1 / f - 1 / zc);
      if (!(vc > 0) || zc <= f) p.fail("focus_distance", "must exceed the focal length");
      if (travel / 2 >= vc) p.fail("sensor_travel", "moves the sensor onto the lens");
      d_near = 1 / f - 1 / (vc + travel / 2);
      d_far = 1 / f - 1 / (vc - travel / 2);
    } else {
      d_near = diopters_of("focus_near");
      d_far = diopters_of("focus_far");
      if (d_near < d_far) p.fail("focus_near", "must be nearer than focus_far");
    }
    if (f > 0 && d_near >= 1 / f) p.fail(sweeping ? "focus_near" : "focus_distance", "must exceed the focal length (a real image)");
    if ((law_ == SweepLaw::SensorLinear || physical_) && f == 0)
      p.fail(physical_ ? "magnification" : "sweep", "needs focal_length (the sensor's distance)");
    if (law_ == SweepLaw::SensorLinear) {
      v_near_ = 1 / (1 / f - d_near);
      v_far_ = 1 / (1 / f - d_far);
      v_ref_ = 0.5 * (v_near_ + v_far_);
      d_c_ = 1 / f - 1 / v_ref_;
      // The local sweep rate at t = 0: dD/dt = ν / v².
      delta_ = (v_near_ - v_far_) / T_ / (v_ref_ * v_ref_);
    } else {
      d_c_ = 0.5 * (d_near + d_far);
      delta_ = (d_near - d_far) / T_;
      v_ref_ = f > 0 ? 1 / (1 / f - d_c_) : 0;
    }
    // Without a focal length the film scale comes from the fov, which is then the scale at v_ref.
    k_ref_ = g_.pixel_pitch > 0 ? g_.pixel_pitch / v_ref_ : g_.fov_scale;
    if (g_.pixel_pitch > 0 && !(v_ref_ > 0)) p.fail("sensor_width", "needs a focal length shorter than the focus distance");
  }

  // Focus in diopters and sensor distance (0 if unknown) at time t seconds.
  double diopters_at(double t) const {
    if (law_ == SweepLaw::SensorLinear) return 1 / g_.focal_length - 1 / sensor_at(t);
    return d_c_ + delta_ * t;
  }
  double sensor_at(double t) const {
    if (law_ == SweepLaw::SensorLinear) return 0.5 * (v_near_ + v_far_) + (v_near_ - v_far_) / T_ * t;
    return g_.focal_length > 0 ? 1 / (1 / g_.focal_length - diopters_at(t)) : 0;
  }

  std::optional<CameraRay> generate_ray(const CameraSample& s) const override {
    if (s.aim && aimed_) {
      AimedLensTime a = sample_aimed_lens_time(*g_.bokeh, *s.aim, s.lens, s.time);
      CameraRay r = ray_through(s.film, a.p, a.time, g_.bokeh->efficiency() * float(a.weight));
      r.lens_time_weight = float(a.weight);
      return r;
    }
    BokehSample b = g_.bokeh->sample(s.lens);
    return ray_through(s.film, b.p, s.time, b.weight);
  }

  // The ray from film point `film` through unit-disc lens point `lens` at normalised time `time`.
  CameraRay ray_through(Vec2 film, Vec2 lens, float time, float weight) const {
    const double t = (double(time) - 0.5) * T_;
    const float D = float(diopters_at(t));
    float k = float(k_ref_), weight_scale = 1;
    if (physical_) {
      double v = sensor_at(t);
      k = float(k_ref_ * v_ref_ / v);
      weight_scale = float(sqr(v_ref_ / v));
    }
    Vec3 d = g_.film_direction(film, k);
    Vec3 o{lens.x * g_.aperture_radius, -lens.y * g_.aperture_radius, 0};
    Vec3 dir = d - o * D;
    Ray r{c2w_.point(o), normalize(c2w_.vector(dir)), std::numeric_limits<float>::infinity(), time};
    return CameraRay{r, weight * weight_scale};
  }

  // Lens point p lands (generate_ray's geometry, reference magnification) at raster offset
  // g(τ)·p from the pinhole image, g(τ) = (R/k)·(1/z − D(t(τ))): linear in τ for the
  // diopter-linear sweep, nearly so for the sensor-linear one (whose chord is used). A point
  // moving at m raster px/s is at the ray's raster position minus m·T·(τ − ½), so the ray meets
  // the object at offset − m·T·(τ − ½) = a·(τ − τ_s)·(p + μ) + const for a = g(1) − g(0),
  // τ_s = −g(0)/a and μ = −m·T/a.
  std::optional<LensTimeAim> aim(Vec3 p_world, Vec3 v_world) const override {
    if (!aimed_ || !g_.bokeh->has_chord()) return std::nullopt;
    const std::optional<PointDictionary> pd = point_dictionary(p_world, v_world);
    if (!pd || !pd->in_front) return std::nullopt;
    const double inv_z = pd->s + d_c_, scale = g_.aperture_radius / k_ref_;  // s = 1/z − D_c
    const double g0 = scale * (inv_z - diopters_at(-T_ / 2)), g1 = scale * (inv_z - diopters_at(T_ / 2));
    const double a = g1 - g0;
    if (!(std::abs(a) > 1e-9 * std::max(1.0, std::abs(g0)))) return std::nullopt;
    LensTimeAim aim;
    aim.tau_s = -g0 / a;
    aim.mu = {float(-pd->m[0] * T_ / a), float(-pd->m[1] * T_ / a)};
    if (!std::isfinite(aim.tau_s) || !std::isfinite(aim.mu.x) || !std::isfinite(aim.mu.y)) return std::nullopt;
    // Where q fits the point's image badly (a point in focus near an end of the exposure moving
    // at just under half the bowl's motion range: E[weight²] up to 2.4), the weights cost more
    // than the stratification gains. Measured on the textured plane (96² crop, 256 spp), MSE of
    // aimed over plain sampling: 0.39 at E = 1.00 (static), 0.56 at 1.05 (s = 0, |μ| = 0.6), 2.1
    // at 2.4 (s = S/2, |μ| = 0.99).
    if (aimed_weight_second_moment(*g_.bokeh, aim) > kMaxWeightMoment) return std::nullopt;
    return aim;
  }
  bool aims_samples() const override { return aimed_ && g_.bokeh->has_chord(); }
  std::optional<CameraRay> central_ray(Vec2 film, float time) const override { return ray_through(film, {0, 0}, time, 1); }

  float exposure() const override { return T_; }
  const Affine& world_to_camera() const override { return w2c_; }

  // The paper's dictionary (model note): A = v_ref·D/p = D/k_ref, w = δ, S = δ·T.
  double A() const { return 2 * g_.aperture_radius / k_ref_; }

  json describe() const override {
    json j = {{"type", sweeping_ ? "focus_sweep" : "thin_lens"},
              {"exposure", T_},
              {"sweep", law_ == SweepLaw::SensorLinear ? "sensor_linear" : "diopter_linear"},
              {"magnification", physical_ ? "physical" : "compensated"},
              {"aperture_radius", g_.aperture_radius},
              {"pixel_scale", k_ref_},
              {"focus_diopters_centre", d_c_},
              {"focus_distance_centre", d_c_ > 0 ? 1 / d_c_ : INFINITY},
              {"bokeh", g_.bokeh->describe()},
              {"bokeh_efficiency", g_.bokeh->efficiency()},
              {"camera_to_world", c2w_.m}};
    if (sweeping_) {
      j["aimed_sampling"] = aimed_;
      j["focus_near"] = 1 / diopters_at(T_ / 2);
      j["focus_far"] = diopters_at(-T_ / 2) > 0 ? 1 / diopters_at(-T_ / 2) : INFINITY;
    }
    if (g_.focal_length > 0) {
      j["focal_length"] = g_.focal_length;
      j["sensor_distance_ref"] = v_ref_;
      if (sweeping_) j["sensor_travel"] = sensor_at(T_ / 2) - sensor_at(-T_ / 2);
    }
    if (g_.pixel_pitch > 0) j["pixel_pitch"] = g_.pixel_pitch;
    j["paper"] = dictionary_json(*dictionary());
    return j;
  }

  double pixel_scale() const override { return k_ref_; }

  std::optional<CameraDictionary> dictionary() const override {
    CameraDictionary d;
    d.A = A();
    d.w = delta_;
    // S is the diopter span actually swept: δ·T for the diopter-linear law, and under the
    // sensor-linear law (where δ is the rate at t = 0) slightly more.
    d.S = diopters_at(T_ / 2) - diopters_at(-T_ / 2);
    d.T = T_;
    d.M_disc = d.A * d.w / std::sqrt(3.0);
    d.M_bowl = d.A * d.w;
    d.pixel_scale = k_ref_;
    return d;
  }

  std::optional<PointDictionary> point_dictionary(Vec3 p_world, Vec3 v_world) const override {
    Vec3 pc = w2c_.point(p_world), vc = w2c_.vector(v_world);
    PointDictionary d;
    if (!(pc.z > 0)) return d;
    d.in_front = true;
    double z = pc.z;
    d.s = 1 / z - d_c_;
    // Image motion of the chief ray, in raster pixels per second (y down).
    d.m[0] = (vc.x * z - pc.x * vc.z) / (z * z) / k_ref_;
    d.m[1] = -(vc.y * z - pc.y * vc.z) / (z * z) / k_ref_;
    d.speed = std::hypot(d.m[0], d.m[1]);
    if (delta_ != 0) {
      // When the focus passes the point: s/δ for the diopter-linear law; under the sensor-linear
      // law, when the sensor reaches the point's image distance (if it has a real image).
      if (law_ != SweepLaw::SensorLinear) d.in_focus_time = d.s / delta_;
      else if (1 / g_.focal_length > 1 / z)
        d.in_focus_time = (1 / (1 / g_.focal_length - 1 / z) - 0.5 * (v_near_ + v_far_)) * T_ / (v_near_ - v_far_);
    }
    d.depth_velocity = vc.z;  // the paper's model assumes in-plane motion only
    return d;
  }

  std::optional<Placement> place(double s, Vec2 m, Vec2 raster) const override {
    double D = d_c_ + s;
    if (!(D > 0)) return std::nullopt;
    double z = 1 / D;
    Vec3 dir = g_.film_direction(raster, float(k_ref_));
    Vec3 pc{float(dir.x * z), float(dir.y * z), float(z)};
    Vec3 vc{float(m.x * k_ref_ * z), float(-m.y * k_ref_ * z), 0};
    return Placement{c2w_.point(pc), c2w_.vector(vc)};
  }

 private:
  bool sweeping_;
  Affine c2w_, w2c_;
  LensGeometry g_;
  float T_ = 1;
  SweepLaw law_ = SweepLaw::DiopterLinear;
  bool physical_ = false;
  bool aimed_ = false;
  double d_c_ = 1, delta_ = 0, v_ref_ = 0, k_ref_ = 0, v_near_ = 0, v_far_ = 0;
};

CameraRegistry::Registration reg_sweep("focus_sweep", [](Params& p, const FilmGeometry& f) {
  return std::make_unique<SweptThinLens>(p, f, true);
});
CameraRegistry::Registration reg_thin("thin_lens", [](Params& p, const FilmGeometry& f) {
  return std::make_unique<SweptThinLens>(p, f, false);
});

}  // namespace
}  // namespace sweep
