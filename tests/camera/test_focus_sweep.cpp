// The focus-sweep camera against the model note: the paper's dictionary, the instant of focus
// t = s/w with the instantaneous bokeh diameter A·|w·t − s| at other times, the thin lens as a zero
// sweep, sensor-linear sweeps, and the focus breathing of `physical` magnification.
#include <catch2/catch.hpp>

#include <fstream>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

json point_scene() {
  std::ifstream in(std::string(SWEEP_SOURCE_DIR) + "/scenes/point_source.json");
  return json::parse(in);
}

// Spread (max distance from the chief ray, in pixels) of the rays through raster point `px` at
// time u, measured where they cross the plane at camera depth z.
double blur_radius_px(const Scene& s, Vec2 px, float u, double z, double k_ref) {
  const Affine& w2c = s.camera->world_to_camera();
  std::vector<Vec3> pts;
  Pcg32 rng(9);
  auto cross_at = [&](const Ray& r) {
    Vec3 o = w2c.point(r.o), d = w2c.vector(r.d);
    return o + d * float((z - o.z) / d.z);
  };
  double worst = 0;
  Vec3 centre{0, 0, 0};
  for (int i = 0; i < 400; ++i) {
    auto cr = s.camera->generate_ray({px, {rng.next_float(), rng.next_float()}, u});
    pts.push_back(cross_at(cr->ray));
  }
  // The centre: the ray through the lens centre (the disc's concentric map sends u = (½, ½) there).
  auto chief = s.camera->generate_ray({px, {0.5f, 0.5f}, u});
  centre = cross_at(chief->ray);
  for (auto& p : pts) worst = std::max(worst, double(length(p - centre)));
  // World distance at depth z to pixels: one pixel spans k_ref·z.
  return worst / (k_ref * z);
}

}  // namespace

TEST_CASE("focus_sweep reports the paper's dictionary for the point-source scene", "[focus_sweep]") {
  auto s = scene_from(point_scene());
  json c = s->camera->describe();
  // f = 50 mm, D = 18.5 mm, p = 10 µm, sweep 1 D → 2 D in 1 s: A = v_ref·D/p = 100, w = 1, S = 1.
  CHECK(c["paper"]["A"].get<double>() == Approx(100).epsilon(1e-5));
  CHECK(c["paper"]["w"].get<double>() == Approx(1).epsilon(1e-9));
  CHECK(c["paper"]["S"].get<double>() == Approx(1).epsilon(1e-9));
  CHECK(c["paper"]["M_disc"].get<double>() == Approx(100 / std::sqrt(3.0)).epsilon(1e-5));
  CHECK(c["focus_near"].get<double>() == Approx(0.5));
  CHECK(c["focus_far"].get<double>() == Approx(1.0));
  // Placement in paper units round-trips through describe_point.
  json j = point_scene();
  j["objects"][0]["placement"] = {{"s", -0.3}, {"m", {12, -7}}, {"raster", {60, 140}}};
  auto s2 = scene_from(j);
  json o = describe_scene(*s2)["objects"][0];
  CHECK(o["s"].get<double>() == Approx(-0.3).margin(1e-5));
  CHECK(o["m"][0].get<double>() == Approx(12).margin(1e-3));
  CHECK(o["m"][1].get<double>() == Approx(-7).margin(1e-3));
  CHECK(o["in_focus_time"].get<double>() == Approx(-0.3).margin(1e-5));
}

TEST_CASE("a static point is sharp at t = s/w and blurs to diameter A|wt - s| otherwise", "[focus_sweep]") {
  auto s = scene_from(point_scene());
  const double A = 100, w = 1, T = 1, Dc = 1.5, k_ref = 1e-5 / (1 / (20 - Dc));
  for (double slope : {-0.5, 0.5, 0.2}) {  // both ends of the sweep and an interior depth
    double z = 1 / (Dc + slope);
    for (double t : {slope / w, -0.5, 0.0, 0.5}) {
      float u = float(t / T + 0.5);
      double r = blur_radius_px(*s, {140.f, 60.f}, u, z, k_ref);
      double expected = 0.5 * A * std::abs(w * t - slope);
      INFO("s = " << slope << ", t = " << t << ": radius " << r << " px, expected " << expected);
      // 400 disc samples reach the rim to within 1 % of the radius (P(miss) < 1e-3); float
      // rounding of the ray directions adds ~1e-3 px.
      CHECK(r == Approx(expected).margin(0.012 * expected + 2e-3));
    }
  }
}

TEST_CASE("thin_lens is the focus sweep with zero sweep", "[focus_sweep]") {
  json a = point_scene(), b = point_scene();
  a["camera"]["focus_near"] = a["camera"]["focus_far"] = 0.8;
  b["camera"]["type"] = "thin_lens";
  b["camera"].erase("focus_near");
  b["camera"].erase("focus_far");
  b["camera"].erase("sweep");
  b["camera"].erase("magnification");
  b["camera"]["focus_distance"] = 0.8;
  b["objects"][0].erase("placement");
  a["objects"][0].erase("placement");
  auto sa = scene_from(a), sb = scene_from(b);
  Pcg32 rng(1);
  for (int i = 0; i < 100; ++i) {
    CameraSample cs{{rng.next_float() * 201, rng.next_float() * 201}, {rng.next_float(), rng.next_float()}, rng.next_float()};
    Ray ra = sa->camera->generate_ray(cs)->ray, rb = sb->camera->generate_ray(cs)->ray;
    CHECK(length(ra.o - rb.o) < 1e-7f);
    CHECK(length(ra.d - rb.d) < 1e-6f);
  }
}

TEST_CASE("sensor_linear sweeps between the same focus ends, nearly diopter-linear", "[focus_sweep]") {
  json j = point_scene();
  j["camera"]["sweep"] = "sensor_linear";
  auto s = scene_from(j);
  json c = s->camera->describe();
  CHECK(c["focus_near"].get<double>() == Approx(0.5).epsilon(1e-6));
  CHECK(c["focus_far"].get<double>() == Approx(1.0).epsilon(1e-6));
  // v(t) linear: the sensor travel is v(1/f − 2 D) − v(1/f − 1 D).
  double f = 0.05, travel = 1 / (1 / f - 2.0) - 1 / (1 / f - 1.0);
  CHECK(c["sensor_travel"].get<double>() == Approx(travel).epsilon(1e-6));
  // A point at the far end is sharp at t = -T/2 in both laws.
  const double k_ref = 1e-5 / c["sensor_distance_ref"].get<double>();
  CHECK(blur_radius_px(*s, {100.f, 100.f}, 0.f, 1.0, k_ref) < 0.01);
  // The dictionary's S is the diopter span swept (2 D − 1 D), and in_focus_time is when the
  // sensor reaches a point's image distance: the sweep's ends at ∓T/2, and 1.5 D not at 0 (the
  // sensor's midpoint focuses 1/(1/f − v_c) ≠ 1.5 D) but at (v(1.5 D) − v_c)/ν.
  CHECK(c["paper"]["S"].get<double>() == Approx(1).epsilon(1e-9));
  Affine c2w = s->camera->world_to_camera().inverse();
  auto in_focus = [&](double z) {
    return s->camera->describe_point(c2w.point({0, 0, float(z)}), {0, 0, 0})["in_focus_time"].get<double>();
  };
  auto v = [&](double d) { return 1 / (1 / f - d); };
  double vc = 0.5 * (v(2.0) + v(1.0)), nu = v(2.0) - v(1.0);  // T = 1 s
  CHECK(in_focus(1.0) == Approx(-0.5).margin(1e-5));
  CHECK(in_focus(0.5) == Approx(0.5).margin(1e-5));
  CHECK(in_focus(1 / 1.5) == Approx((v(1.5) - vc) / nu).margin(1e-5));
  CHECK(std::abs(in_focus(1 / 1.5)) > 1e-3);  // the laws differ there, by more than the tolerance
}

TEST_CASE("physical magnification breathes by v(t)/v_ref, compensated does not", "[focus_sweep]") {
  // A pinhole-sized aperture isolates the magnification: an off-axis static point's image then
  // slides radially from r0·v(-T/2)/v_ref to r0·v(T/2)/v_ref over the exposure.
  for (std::string mag : {"physical", "compensated"}) {
    json j = point_scene();
    j["camera"]["magnification"] = mag;
    j["camera"].erase("f_number");
    j["camera"]["aperture_radius"] = 1e-9;
    j["objects"][0]["placement"] = {{"s", 0.0}, {"raster", {180.5, 100.5}}};
    auto s = scene_from(j);
    const double f = 0.05, vref = 1 / (1 / f - 1.5);
    double r0 = 80;  // raster distance from the centre (100.5, 100.5)
    std::vector<double> xs;
    for (float u : {0.f, 0.25f, 0.5f, 0.75f, 1.f}) {
      // Where does the point image at time u? Search along the row for the ray that hits it.
      const Affine& w2c = s->camera->world_to_camera();
      Vec3 p = w2c.point(s->objects[0].world_point(s->objects[0].reference_point(), u));
      double best = 0, best_d = 1e30;
      for (double x = 150; x < 200; x += 0.01) {
        Ray r = s->camera->generate_ray({{float(x), 100.5f}, {0.5f, 0.5f}, u})->ray;
        Vec3 o = w2c.point(r.o), d = w2c.vector(r.d);
        Vec3 q = o + d * ((p.z - o.z) / d.z);
        if (std::abs(q.x - p.x) < best_d) {
          best_d = std::abs(q.x - p.x);
          best = x;
        }
      }
      double t = u - 0.5, v = 1 / (1 / f - (1.5 + t));
      double expected = 100.5 + r0 * (mag == "physical" ? v / vref : 1.0);
      INFO(mag << " at u = " << u << ": image at x = " << best << ", expected " << expected);
      CHECK(best == Approx(expected).margin(0.02));
      xs.push_back(best);
    }
    double smear = xs.back() - xs.front();
    double predicted = mag == "physical" ? r0 * (1 / (1 / f - 2.0) - 1 / (1 / f - 1.0)) / vref : 0.0;
    INFO(mag << ": radial smear " << smear << " px, predicted " << predicted);
    CHECK(smear == Approx(predicted).margin(0.03));
  }
}

TEST_CASE("camera ray weights carry the bokeh's efficiency and the physical irradiance falloff", "[focus_sweep]") {
  // A ray's weight scales the light it brings to the film: the bokeh's efficiency η (the share of
  // the full disc's light its aperture passes: disc and bowl 1, clipped bowl α − α²/4, regular
  // N-gon (N/2)·sin(2π/N)/π) and, for physical magnification, the (v_ref/v(t))² by which
  // irradiance falls as the sensor moves away. In the point scene (f = 50 mm, D_c = 1.5 D,
  // w = 1 D/s, T = 1 s) v(t) = 1/(20 − 1.5 − t) m, so the factor is ((18.5 − t)/18.5)².
  struct Case {
    json bokeh;
    double eta;
  };
  const std::vector<Case> cases = {{{{"type", "disc"}}, 1.0},
                                   {{{"type", "bowl"}}, 1.0},
                                   {{{"type", "clipped_bowl"}, {"alpha", 0.5}}, 0.5 - 0.25 / 4},
                                   {{{"type", "polygon"}, {"blades", 6}}, 3 * std::sin(2 * kPiD / 6) / kPiD}};
  for (const auto& c : cases)
    for (std::string mag : {"compensated", "physical"}) {
      json j = point_scene();
      j["camera"]["bokeh"] = c.bokeh;
      j["camera"]["magnification"] = mag;
      auto s = scene_from(j);
      Pcg32 rng(3);
      for (double t : {-0.5, 0.0, 0.5}) {
        double expected = c.eta * (mag == "physical" ? sqr((18.5 - t) / 18.5) : 1.0);
        for (int i = 0; i < 64; ++i) {
          auto cr = s->camera->generate_ray({{rng.next_float() * 201, rng.next_float() * 201},
                                             {rng.next_float(), rng.next_float()}, float(t + 0.5)});
          REQUIRE(cr);
          INFO(c.bokeh.dump() << ", " << mag << ", t = " << t);
          CHECK(cr->weight == Approx(expected).epsilon(1e-5));
        }
      }
    }
}
