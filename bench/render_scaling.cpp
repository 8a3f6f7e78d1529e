// The scaling sweep of `sweep bench render`: how the path tracer's cost grows with the triangle
// count (a tessellated sphere in the bench room, 10³ to 10⁶ triangles: a BVH's cost per ray
// grows with the logarithm of the count at most), with resolution and spp (linear: the cost per
// camera sample stays flat), and with object motion (the tessellated sphere static, moving, and
// keyframed with a rotation: Embree's motion blur, linear in time and with many time steps).
// Every group's runs are interleaved, best of three (one in --quick).
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>

#include "bench/render_scaling.h"
#include "renderer/install_paths.h"
#include "renderer/render.h"

namespace sweep {
namespace {

// A UV sphere of about `n` triangles (rings × segments, one triangle per segment at the poles).
json uv_sphere(int n, Vec3 c, float radius) {
  const int rings = std::max(3, int(std::lround(std::sqrt(n / 4.0)))), segments = 2 * rings;
  std::vector<double> pos;
  std::vector<int64_t> idx;
  auto vertex = [&](int ring, int seg) { return ring == 0 ? 0 : ring == rings ? 1 + (rings - 1) * segments : 1 + (ring - 1) * segments + seg % segments; };
  pos.insert(pos.end(), {c.x, c.y + radius, c.z});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      double th = kPiD * r / rings, ph = 2 * kPiD * s / segments;
      pos.insert(pos.end(), {c.x + radius * std::sin(th) * std::cos(ph), c.y + radius * std::cos(th), c.z + radius * std::sin(th) * std::sin(ph)});
    }
  pos.insert(pos.end(), {c.x, c.y - radius, c.z});
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      int a = vertex(r, s), b = vertex(r, s + 1), d = vertex(r + 1, s), e = vertex(r + 1, s + 1);
      if (r > 0) idx.insert(idx.end(), {a, d, b});
      if (r + 1 < rings) idx.insert(idx.end(), {b, d, e});
    }
  return {{"type", "mesh"}, {"positions", pos}, {"indices", idx}};
}

struct Timing {
  std::optional<RenderResult> best;
  void keep(RenderResult r) {
    if (!best || r.seconds < best->seconds) best = std::move(r);
  }
  double rays_per_second() const { return double(best->stats.rays + best->stats.shadow_rays) / best->seconds; }
  double cpu_ns_per_sample() const { return 1e9 * best->cpu_seconds / double(best->samples); }
};

// Renders every scene `rounds` times, interleaved, keeping each one's best.
std::vector<Timing> time_all(const std::vector<std::unique_ptr<Scene>>& scenes, const std::vector<int>& spp, int threads, int rounds) {
  std::vector<Timing> t(scenes.size());
  for (int k = 0; k < rounds; ++k)
    for (size_t i = 0; i < scenes.size(); ++i) {
      RenderOptions ro;
      ro.threads = threads;
      ro.spp = spp[i];
      t[i].keep(render(*scenes[i], ro));
    }
  return t;
}

}  // namespace

json render_scaling(const BenchOptions& o, int threads) {
  const std::string path = data_file("scenes/cornell_diffuse.json");
  json base;
  {
    std::ifstream in(path);
    base = json::parse(in);
  }
  base["integrator"]["max_depth"] = 5;
  const int rounds = o.quick ? 1 : 3;
  const int res = o.quick ? 32 : 128, spp = o.quick ? 2 : 8;
  // objects[7] is the still ball (centre (0.5, 0.25, -0.4), radius 0.25): tessellated here.
  auto with_mesh = [&](int triangles, const std::function<void(json&)>& edit) {
    json j = base;
    j["film"]["resolution"] = {res, res};
    j["objects"][7]["shape"] = uv_sphere(triangles, {0, 0, 0}, 0.25f);
    j["objects"][7]["transform"] = json::array({json{{"translate", {0.5, 0.25, -0.4}}}});
    if (edit) edit(j);
    return load_scene_json(std::move(j), path);
  };
  json out;

  // Triangles.
  std::vector<int> counts = o.quick ? std::vector<int>{1000, 10000} : std::vector<int>{1000, 10000, 100000, 1000000};
  {
    std::vector<std::unique_ptr<Scene>> scenes;
    std::vector<int> triangles;
    for (int n : counts) {
      scenes.push_back(with_mesh(n, nullptr));
      triangles.push_back(int(scenes.back()->resolved["objects"][7]["shape"]["indices"].size() / 3));
    }
    auto t = time_all(scenes, std::vector<int>(scenes.size(), spp), threads, rounds);
    json rows = json::array();
    for (size_t i = 0; i < scenes.size(); ++i)
      rows.push_back({{"triangles", triangles[i]},
                      {"rays_per_second", t[i].rays_per_second()},
                      {"slowdown_vs_first", t[0].rays_per_second() / t[i].rays_per_second()},
                      {"log_count_ratio", std::log(double(triangles[i])) / std::log(double(triangles[0]))}});
    out["triangles"] = {{"scene", "cornell_diffuse with its still ball as a UV-sphere mesh, " + std::to_string(res) + "², " +
                                      std::to_string(spp) + " spp"},
                        {"rows", rows},
                        {"peak_rss_mb", peak_rss_mb()}};
  }

  // Resolution and spp, on the analytic room (the bench scene).
  {
    std::vector<int> sizes = o.quick ? std::vector<int>{16, 32} : std::vector<int>{64, 128, 256};
    std::vector<int> spps = o.quick ? std::vector<int>{1, 2} : std::vector<int>{4, 16, 64};
    std::vector<std::unique_ptr<Scene>> scenes;
    std::vector<int> sp;
    for (int s : sizes) {
      json j = base;
      j["film"]["resolution"] = {s, s};
      scenes.push_back(load_scene_json(std::move(j), path));
      sp.push_back(spp);
    }
    for (int n : spps) {
      json j = base;
      j["film"]["resolution"] = {res, res};
      scenes.push_back(load_scene_json(std::move(j), path));
      sp.push_back(n);
    }
    auto t = time_all(scenes, sp, threads, rounds);
    json rr = json::array(), sr = json::array();
    for (size_t i = 0; i < sizes.size(); ++i)
      rr.push_back({{"resolution", sizes[i]}, {"spp", spp}, {"seconds", t[i].best->seconds}, {"cpu_ns_per_camera_sample", t[i].cpu_ns_per_sample()}});
    for (size_t i = 0; i < spps.size(); ++i) {
      const Timing& x = t[sizes.size() + i];
      sr.push_back({{"resolution", res}, {"spp", spps[i]}, {"seconds", x.best->seconds}, {"cpu_ns_per_camera_sample", x.cpu_ns_per_sample()}});
    }
    out["resolution"] = rr;
    out["spp"] = sr;
  }

  // Object motion: the 10⁴-triangle sphere static, moving 0.4 m/s, keyframed (moving and turning
  // 60° over the exposure: many Embree time steps). The analytic ball is static in all three.
  {
    const int n = 10000;
    auto still = [](json& j) { j["objects"][6].erase("motion"); };
    std::vector<std::unique_ptr<Scene>> scenes;
    scenes.push_back(with_mesh(n, still));
    scenes.push_back(with_mesh(n, [&](json& j) {
      still(j);
      j["objects"][7]["motion"] = {{"velocity", {0.4, 0, 0}}};
    }));
    scenes.push_back(with_mesh(n, [&](json& j) {
      still(j);
      // Keyframes replace the placement: turn about the sphere's own axis, then move it there.
      j["objects"][7].erase("transform");
      auto key = [](double t, double dx, double deg) {
        return json{{"time", t}, {"transform", json::array({json{{"rotate", {deg, 0, 1, 0}}}, json{{"translate", {0.5 + dx, 0.25, -0.4}}}})}};
      };
      j["objects"][7]["motion"] = {{"keyframes", json::array({key(-0.5, -0.2, -30), key(0.5, 0.2, 30)})}};
    }));
    auto t = time_all(scenes, std::vector<int>(3, spp), threads, rounds);
    const char* names[] = {"static", "moving", "keyframed"};
    json rows = json::array();
    for (int i = 0; i < 3; ++i)
      rows.push_back({{"motion", names[i]}, {"rays_per_second", t[i].rays_per_second()}, {"cost_over_static", t[0].rays_per_second() / t[i].rays_per_second()}});
    out["motion"] = rows;
  }
  return out;
}

}  // namespace sweep
