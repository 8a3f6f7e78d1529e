// Benchmark "render": the path tracer on the bench Cornell room (scenes/cornell_diffuse.json, 256²,
// max depth 5) against bare Embree on the same scene and ray count, at 1 and at the full thread
// count, the same room with each pixel filter, and the pbrt-v4 comparison scene
// (scenes/cornell_motion.json, pbrt's Gaussian filter, 64 spp), all interleaved in one run. Prints
// camera samples per CPU-second, rays/s, the path-tracer/Embree ray-rate ratio, the 1 → N thread
// speed-up, each filter's cost relative to the box, peak memory at a low and a high sample count
// (it must follow the film), and the scaling sweep of bench/render_scaling.cpp.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "bench/bench.h"
#include "bench/render_scaling.h"
#include "renderer/install_paths.h"
#include "renderer/render.h"
#include "renderer/sampler.h"
#include "renderer/sampling.h"

namespace sweep {

double peak_rss_mb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

// Random walks of diffuse bounces through the same Embree scene, `n_rays` rtcIntersect1 calls in
// all: the cheapest way to spend that many rays on this scene's ray distribution.
double bare_embree_seconds(const Scene& scene, uint64_t n_rays, int threads) {
  const int width = scene.film.width, height = scene.film.height;
  const uint64_t paths = std::max<uint64_t>(1, n_rays / 5);  // ~5 rays a path, like the tracer
  const uint64_t chunk = 4096;
  const uint64_t n_chunks = (paths + chunk - 1) / chunk;
  std::atomic<uint64_t> cast{0};
  auto t0 = std::chrono::steady_clock::now();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<uint64_t>(0, n_chunks), [&](const tbb::blocked_range<uint64_t>& r) {
      set_embree_thread_flags();
      uint64_t local = 0;
      for (uint64_t c = r.begin(); c != r.end(); ++c) {
        Pcg32 rng(c + 1);
        for (uint64_t i = 0; i < chunk && local < n_rays; ++i) {
          CameraSample cs{{rng.next_float() * width, rng.next_float() * height}, {rng.next_float(), rng.next_float()}, rng.next_float()};
          auto cr = scene.camera->generate_ray(cs);
          if (!cr) continue;
          Ray ray = cr->ray;
          for (int depth = 0; depth < 5; ++depth) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            RTCRayHit rh{};
            rh.ray.org_x = ray.o.x; rh.ray.org_y = ray.o.y; rh.ray.org_z = ray.o.z;
            rh.ray.dir_x = ray.d.x; rh.ray.dir_y = ray.d.y; rh.ray.dir_z = ray.d.z;
            rh.ray.tnear = 0; rh.ray.tfar = std::numeric_limits<float>::infinity();
            rh.ray.time = ray.time; rh.ray.mask = 0xFFFFFFFFu;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene.accel.handle(), &ctx, &rh);
            ++local;
            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
            Vec3 n = normalize(Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
            if (dot(n, ray.d) > 0) n = -n;
            Vec3 p = ray.o + ray.d * rh.ray.tfar;
            Vec3 d = Frame(n).to_world(sample_cosine_hemisphere({rng.next_float(), rng.next_float()}));
            ray = Ray{offset_ray_origin(p, n, d), d, std::numeric_limits<float>::infinity(), ray.time};
          }
        }
      }
      cast += local;
    });
  });
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return secs * double(n_rays) / double(std::max<uint64_t>(1, cast.load()));  // scale to exactly n_rays
}

namespace {

// The filters `--filter` may name, as the scene file spells them.
const std::vector<std::string> kFilters = {"tent", "gaussian", "gaussian_pbrt", "mitchell", "lanczos"};

std::string filter_override(const std::string& type) { return "film.filter={\"type\": \"" + type + "\"}"; }

// The run with the least wall time of several (the least disturbed on a shared host).
struct Best {
  std::optional<RenderResult> r;
  void keep(RenderResult x) {
    min_cpu = std::min(min_cpu, x.cpu_seconds);
    if (!r || x.seconds < r->seconds) r = std::move(x);
  }
  // Over the run with the least CPU time (CPU time is inflated by contention too, less so).
  double samples_per_cpu_second() const { return double(r->samples) / min_cpu; }
  double min_cpu = std::numeric_limits<double>::infinity();
};

// The filter's own cost: nanoseconds per PixelFilter::sample() call on one thread, best of five
// batches of a million (a sum of the offsets and weights keeps the calls from being optimised out).
double filter_sample_ns(const PixelFilter& f, bool quick) {
  const int n = quick ? 100000 : 1000000;
  double best = std::numeric_limits<double>::infinity(), sink = 0;
  for (int b = 0; b < 5; ++b) {
    Pcg32 rng(uint64_t(b) + 1);
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      FilterSample s = f.sample({rng.next_float(), rng.next_float()});
      sink += s.offset.x + s.offset.y + s.weight;
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  volatile double keep = sink;
  (void)keep;
  // The two random numbers a call takes are timed too: subtract them by timing them alone.
  double rng_only = std::numeric_limits<double>::infinity();
  for (int b = 0; b < 5; ++b) {
    Pcg32 rng(uint64_t(b) + 1);
    auto t0 = std::chrono::steady_clock::now();
    float acc = 0;
    for (int i = 0; i < n; ++i) acc += rng.next_float() + rng.next_float();
    volatile float k = acc;
    (void)k;
    rng_only = std::min(rng_only, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 1e9 * std::max(0.0, best - rng_only) / n;
}

json run(const BenchOptions& o) {
  std::vector<std::string> sets = {"film.resolution=[256,256]", "integrator.max_depth=5"};
  int spp = o.quick ? 2 : 16;
  if (o.quick) sets[0] = "film.resolution=[64,64]";
  auto scene = load_scene(data_file("scenes/cornell_diffuse.json"), sets);
  int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  std::vector<std::string> filters = kFilters;
  if (!o.filter.empty() && o.filter != "all") filters = {o.filter};
  if (o.filter == "box") filters.clear();
  std::vector<std::unique_ptr<Scene>> filter_scenes;
  for (const auto& f : filters) {
    auto fs = sets;
    fs.push_back(filter_override(f));
    filter_scenes.push_back(load_scene(data_file("scenes/cornell_diffuse.json"), fs));
  }
  // The pbrt-v4 comparison scene as written (256², 64 spp; --quick: 32², 4 spp), with its own
  // filter (gaussian_pbrt) and with a box filter.
  std::vector<std::string> motion_sets;
  if (o.quick) motion_sets = {"film.resolution=[32,32]", "sampler.spp=4"};
  auto motion = load_scene(data_file("scenes/cornell_motion.json"), motion_sets);
  motion_sets.push_back(filter_override("box"));
  auto motion_box = load_scene(data_file("scenes/cornell_motion.json"), motion_sets);

  // Each timing is the best of five runs, and the runs are interleaved (one thread, all threads,
  // bare Embree, each filter, the pbrt scene, then again): the machines are shared, the minimum is
  // the least disturbed estimate of what the code costs, and interleaving exposes all timings to
  // the same slow spells, so the ratios do not depend on when the host happened to be busy.
  RenderOptions ro;
  ro.spp = spp;
  ro.threads = 1;
  render(*scene, ro);  // warm-up: page in code and tables
  double rss_low_before = peak_rss_mb();
  RenderOptions ro_all = ro;
  ro_all.threads = threads;
  RenderOptions ro_motion;
  ro_motion.threads = threads;  // the scene's own spp
  Best one, all, pbrt_scene, pbrt_scene_box;
  std::vector<Best> filtered(filters.size());
  double bare = std::numeric_limits<double>::infinity(), bare_one = bare;
  const int rounds = o.quick ? 1 : 5;
  for (int i = 0; i < rounds; ++i) {
    one.keep(render(*scene, ro));
    all.keep(render(*scene, ro_all));
    bare = std::min(bare, bare_embree_seconds(*scene, all.r->stats.rays + all.r->stats.shadow_rays, threads));
    bare_one = std::min(bare_one, bare_embree_seconds(*scene, one.r->stats.rays + one.r->stats.shadow_rays, 1));
    for (size_t f = 0; f < filters.size(); ++f) filtered[f].keep(render(*filter_scenes[f], ro_all));
    pbrt_scene.keep(render(*motion, ro_motion));
    pbrt_scene_box.keep(render(*motion_box, ro_motion));
  }
  double rss_low = peak_rss_mb();
  uint64_t pt_rays = all.r->stats.rays + all.r->stats.shadow_rays;
  ro_all.spp = spp * 8;
  RenderResult many = render(*scene, ro_all);
  double rss_high = peak_rss_mb();

  json j;
  j["scene"] = "scenes/cornell_diffuse.json " + std::to_string(scene->film.width) + "x" + std::to_string(scene->film.height) +
               ", max depth 5, box filter";
  j["spp"] = spp;
  j["threads"] = threads;
  j["camera_samples_per_cpu_second"] = all.samples_per_cpu_second();
  j["camera_samples_per_second"] = double(all.r->samples) / all.r->seconds;
  j["path_tracer_rays_per_second"] = double(pt_rays) / all.r->seconds;
  j["rays_per_camera_sample"] = double(pt_rays) / double(all.r->samples);
  j["bare_embree_rays_per_second"] = double(pt_rays) / bare;
  j["path_tracer_over_embree_ray_rate"] = bare / all.r->seconds;
  j["speedup_1_to_" + std::to_string(threads) + "_threads"] = one.r->seconds / all.r->seconds;
  // Bare Embree's own speed-up on the same host: what the path tracer's could at best be.
  j["bare_embree_speedup_1_to_" + std::to_string(threads) + "_threads"] = bare_one / bare;
  j["path_tracer_over_embree_ray_rate_one_thread"] = bare_one / one.r->seconds;
  // Each filter on the same scene: samples per CPU-second, and its CPU time per sample over the
  // box filter's (1.0 = as cheap as the box; the target is ≤ 1.05).
  // Also each filter's own sampling time per call, and that time over the box scene's CPU time per
  // camera sample: the fraction of a render the filter costs, free of the host's noise.
  const double cpu_ns_per_sample = 1e9 / all.samples_per_cpu_second();
  json fj = json::object();
  const double box_ns = filter_sample_ns(scene->film.filter, o.quick);
  fj["box"] = {{"camera_samples_per_cpu_second", all.samples_per_cpu_second()}, {"cost_over_box", 1.0},
               {"sample_ns", box_ns}, {"sample_share_of_camera_sample", box_ns / cpu_ns_per_sample}};
  for (size_t f = 0; f < filters.size(); ++f) {
    const double ns = filter_sample_ns(filter_scenes[f]->film.filter, o.quick);
    fj[filters[f]] = {{"camera_samples_per_cpu_second", filtered[f].samples_per_cpu_second()},
                      {"cost_over_box", all.samples_per_cpu_second() / filtered[f].samples_per_cpu_second()},
                      {"sample_ns", ns},
                      {"sample_share_of_camera_sample", ns / cpu_ns_per_sample},
                      {"sample_cost_over_box_by_sample_ns", (cpu_ns_per_sample + ns - box_ns) / cpu_ns_per_sample}};
  }
  j["filters"] = fj;
  j["pbrt_scene"] = {
      {"scene", "scenes/cornell_motion.json " + std::to_string(motion->film.width) + "x" + std::to_string(motion->film.height) + ", " +
                    std::to_string(pbrt_scene.r->spp) + " spp, gaussian_pbrt filter"},
      {"camera_samples_per_cpu_second", pbrt_scene.samples_per_cpu_second()},
      {"camera_samples_per_cpu_second_box_filter", pbrt_scene_box.samples_per_cpu_second()},
      {"rays_per_camera_sample", double(pbrt_scene.r->stats.rays + pbrt_scene.r->stats.shadow_rays) / double(pbrt_scene.r->samples)},
      {"pbrt_v4_camera_samples_per_cpu_second", 153e3},  // issue #16's measurement on this machine kind
      {"over_pbrt_v4", pbrt_scene.samples_per_cpu_second() / 153e3},
      {"seconds", pbrt_scene.r->seconds}};
  j["peak_rss_mb_at_" + std::to_string(spp) + "_spp"] = rss_low;
  j["peak_rss_mb_at_" + std::to_string(spp * 8) + "_spp"] = rss_high;
  j["rss_growth_mb_8x_samples"] = rss_high - std::max(rss_low, rss_low_before);
  j["seconds"] = {{"one_thread", one.r->seconds}, {"all_threads", all.r->seconds}, {"bare_embree", bare}, {"8x_spp", many.seconds}};
  j["scaling"] = render_scaling(o, threads);
  return j;
}

BenchRegistration reg("render", "Path tracer vs bare Embree on the Cornell room; filters; the pbrt-v4 scene; thread scaling; memory; how cost grows", run);

}  // namespace
}  // namespace sweep
