// Aimed lens-and-time sampling (camera/lens_time_aim.h, issue #17): unbiased for every aim, and on
// the focus sweep's own model the image of a point depends on the first two uniforms only.
#include <catch2/catch.hpp>

#include <fstream>
#include <cstring>
#include <functional>

#include "camera/lens_time_aim.h"
#include "renderer/sampler.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

json plane_scene() {
  std::ifstream in(std::string(SWEEP_SOURCE_DIR) + "/scenes/textured_plane.json");
  return json::parse(in);
}

// Where the plane's own (object-space) point seen by the ray is: the texture coordinate that the
// integrand depends on.
Vec3 object_point(const Scene& s, const Ray& r) {
  SurfaceHit hit;
  REQUIRE(s.accel.intersect(r, hit));
  const SceneObject& obj = s.object(hit.object);
  return obj.instanced ? obj.motion.at(r.time).inverse().point(hit.p) : hit.p;
}

}  // namespace

TEST_CASE("aimed samples of the textured plane image one object point per image uniform", "[camera][aim]") {
  auto s = scene_from(plane_scene());
  const Camera& cam = *s->camera;
  REQUIRE(cam.aims_samples());
  // One texel of the 512-texel plane, the integrand's scale.
  const double texel = 0.063147 / 512;
  for (Vec2 px : {Vec2{192.5f, 192.5f}, Vec2{40.5f, 300.5f}}) {
    auto chief = cam.generate_ray({px, {0.5f, 0.5f}, 0.5f});
    SurfaceHit hit;
    REQUIRE(s->accel.intersect(chief->ray, hit));
    const SceneObject& obj = s->object(hit.object);
    Vec3 v = obj.motion.velocity(obj.motion.at(0.5f).inverse().point(hit.p), cam.exposure());
    std::optional<LensTimeAim> aim = cam.aim(hit.p, v);
    REQUIRE(aim);
    CHECK(aim->tau_s == Approx(0.5).margin(1e-6));  // the plane is at s = 0
    Pcg32 rng(3);
    double worst = 0;
    for (int i = 0; i < 50; ++i) {
      Vec2 ui{rng.next_float(), rng.next_float()};
      CameraSample cs{px, ui, 0.05f, &*aim};
      Vec3 ref = object_point(*s, cam.generate_ray(cs)->ray);
      for (float ul : {0.3f, 0.55f, 0.8f, 0.97f}) {
        cs.time = ul;
        worst = std::max(worst, double(length(object_point(*s, cam.generate_ray(cs)->ray) - ref)));
      }
    }
    INFO("pixel " << px.x << "," << px.y << ": worst spread " << worst / texel << " texels");
    CHECK(worst < 1e-3 * texel);
  }
}

// The weighted aimed samples must reproduce the camera's lens-time measure B(p)·dτ for any aim:
// the weighted mean of a test function equals its exact expectation. N = 2^17 independent
// uniform triples; each check allows 5 standard errors of that weighted mean (estimated from the
// same samples), so a real bias of a few per cent of a function's spread fails while chance
// almost never does (10 functions × 40 cases at 5σ: a false alarm about once in 4000 seeds; the
// seed is fixed, so the run is deterministic).
TEST_CASE("aimed lens-time samples are unbiased for every aim and bokeh", "[camera][aim]") {
  struct Aim {
    double tau_s;
    Vec2 mu;
  };
  // Every branch: the focus inside the exposure (c of both signs), at its ends (τ_s = 0, 1) and
  // outside it (c of one sign); |μ| < 1, = 1 and > 1 (the angle confined to one or two cones).
  const Aim aims[] = {{0.5, {0, 0}},       {0.5, {-0.6f, 0}},   {0.2, {0.3f, 0.4f}}, {1.3, {0, 0.5f}},     {-0.4, {1.5f, -0.2f}},
                      {0.5, {1.2f, 0.3f}}, {1.0, {0, 1.0f}},    {1.3, {1.5f, 0}},    {0.0, {0.4f, 0}},     {1.0, {0.99f, 0}}};
  for (const char* spec : {"disc", "bowl", "clipped_bowl:0.5", "clipped_bowl:1.5"}) {
    auto bokeh = make_bokeh_from_spec(spec);
    REQUIRE(bokeh->has_chord());
    // E|p|² = ∫ r² dF(r) = 1 − ∫ 2r F(r) dr, by the midpoint rule on 10^5 steps.
    double e_r2 = 1;
    const int steps = 100000;
    for (int k = 0; k < steps; ++k) {
      double r = (k + 0.5) / steps;
      e_r2 -= 2 * r * bokeh->radial_cdf(r) / steps;
    }
    struct Check {
      const char* name;
      double exact;
      std::function<double(Vec2, double)> f;
    };
    const std::vector<Check> checks = {
        {"1", 1, [](Vec2, double) { return 1.0; }},
        {"t", 0.5, [](Vec2, double t) { return t; }},
        {"t^2", 1.0 / 3, [](Vec2, double t) { return t * t; }},
        {"p.x", 0, [](Vec2 p, double) { return p.x; }},
        {"p.y", 0, [](Vec2 p, double) { return p.y; }},
        {"p.x t", 0, [](Vec2 p, double t) { return p.x * t; }},
        {"|p|^2", e_r2, [](Vec2 p, double) { return double(p.x) * p.x + double(p.y) * p.y; }},
        {"p.x^2 t", e_r2 / 4, [](Vec2 p, double t) { return p.x * p.x * t; }},
        {"[t<0.3][p.x>0]", 0.15, [](Vec2 p, double t) { return t < 0.3 && p.x > 0 ? 1.0 : 0.0; }},
        {"[|p|<0.5]", bokeh->radial_cdf(0.5), [](Vec2 p, double) { return length(p) < 0.5f ? 1.0 : 0.0; }},
    };
    for (const Aim& a : aims) {
      LensTimeAim aim;
      aim.tau_s = a.tau_s;
      aim.mu = a.mu;
      const int n = 1 << 17;
      std::vector<double> sum(checks.size()), sum2(checks.size());
      Pcg32 rng(11);
      double worst_weight = 0;
      for (int i = 0; i < n; ++i) {
        Vec2 ui{rng.next_float(), rng.next_float()};
        AimedLensTime s = sample_aimed_lens_time(*bokeh, aim, ui, rng.next_float());
        REQUIRE(std::isfinite(s.weight));
        REQUIRE(s.weight >= 0);
        REQUIRE(length(s.p) <= 1.0f);
        REQUIRE((s.time >= 0 && s.time < 1));
        worst_weight = std::max(worst_weight, s.weight);
        for (size_t c = 0; c < checks.size(); ++c) {
          double v = s.weight * checks[c].f(s.p, s.time);
          sum[c] += v;
          sum2[c] += v * v;
        }
      }
      for (size_t c = 0; c < checks.size(); ++c) {
        const double mean = sum[c] / n, se = std::sqrt(std::max(0.0, sum2[c] / n - mean * mean) / n);
        INFO(spec << ", tau_s " << a.tau_s << ", mu (" << a.mu.x << ", " << a.mu.y << "), E[" << checks[c].name << "] = " << mean
                  << " ± " << se << ", exact " << checks[c].exact << ", largest weight " << worst_weight);
        CHECK(std::abs(mean - checks[c].exact) < 5 * se + 1e-9);
      }
    }
  }
}

TEST_CASE("aimed samples of a centred, motionless bowl sweep carry unit weight", "[camera][aim]") {
  // There q is the exact marginal of w, up to the radius table's piecewise-constant density: its
  // 1024 segments match arccos to ~1e-3 except the last few, where arccos falls to 0 at the rim.
  auto bowl = make_bokeh_from_spec("bowl");
  Pcg32 rng(5);
  const int n = 20000;
  int off = 0;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    AimedLensTime s = sample_aimed_lens_time(*bowl, LensTimeAim{}, {rng.next_float(), rng.next_float()}, rng.next_float());
    off += std::abs(s.weight - 1) > 0.01;
    sum += s.weight;
  }
  INFO(off << " of " << n << " weights more than 1 % from 1; mean " << sum / n);
  CHECK(off < n / 100);
  CHECK(sum / n == Approx(1).epsilon(0.01));
}

TEST_CASE("an aimed render is bit-identical for any thread count", "[camera][aim]") {
  // Each pixel's aim is a function of the pixel alone (its central ray), and the E[weight²]
  // check a function of the aim, whichever thread computed it first.
  json j = plane_scene();
  j["film"]["resolution"] = {48, 48};
  j["camera"]["sensor_width"] = 0.00048;
  auto s = scene_from(j);
  Image one = render_scene(*s, 8, 1, 7), two = render_scene(*s, 8, 2, 7);
  REQUIRE(one.data.size() == two.data.size());
  CHECK(std::memcmp(one.data.data(), two.data.data(), one.data.size() * sizeof(float)) == 0);
}
