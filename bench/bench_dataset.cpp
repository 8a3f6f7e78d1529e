// Benchmark "dataset" (issue #12): what the dataset machinery costs. Plans the bundled spec
// (scenes/datasets/fish_blur.json, 512² at 256 spp; --quick: 96² at 8 spp) with a few items and
// 2 shards, then
//   1. renders it with one worker: items per CPU-hour, and the machinery's overhead over the bare
//      renders an item needs (the camera render, the sharp render and its centre-ray id/depth
//      pass): (process CPU - render CPU) / render CPU, i.e. scene loading, noise, the analytic
//      PSFs, EXR writing, hashing and the manifest;
//   2. renders the same plan again in a fresh folder with two workers sharing the cores: the
//      wall-clock items per second of 2 workers over 1 (shard scaling on one machine).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "bench/bench.h"
#include "renderer/install_paths.h"
#include "study/dataset.h"

namespace sweep {
namespace {

nlohmann::json run(const BenchOptions& o) {
  using nlohmann::json;
  const std::string spec = data_file("scenes/datasets/fish_blur.json");
  std::vector<std::string> sets;
  int items = 6;
  if (o.quick) {
    sets = {"spp=8", "set=[\"film.resolution=[96,96]\",\"camera.sensor_width=0.00096\"]", "objects={}"};
    items = 4;
  }
  char tmpl[] = "/tmp/sweep-bench-dataset-XXXXXX";
  if (!mkdtemp(tmpl)) throw std::runtime_error("cannot create a temporary folder");
  const std::string dir = tmpl;
  json out;
  out["spec"] = "scenes/datasets/fish_blur.json" + std::string(o.quick ? " (96x96, 8 spp)" : "");
  out["items"] = items;
  double wall[2] = {0, 0};
  for (int workers : {1, 2}) {
    const std::string ds = dir + "/w" + std::to_string(workers);
    study::PlanOptions po;
    po.shards = 2;
    po.items = items;
    study::plan_dataset(spec, sets, ds, po);
    study::RenderShardOptions ro;
    ro.workers = workers;
    ro.threads = o.threads;
    const auto t0 = std::chrono::steady_clock::now();
    study::RenderShardResult r = study::render_dataset(ds, ro);
    wall[workers - 1] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (workers == 1) {
      const double per_hour = items / (r.cpu_seconds / 3600);
      const double overhead = (r.cpu_seconds - r.render_cpu_seconds) / r.render_cpu_seconds;
      out["cpu_seconds"] = r.cpu_seconds;
      out["render_cpu_seconds"] = r.render_cpu_seconds;
      out["items_per_cpu_hour"] = per_hour;
      out["machinery_overhead"] = overhead;
      std::fprintf(stderr, "  1 worker:  %d items, %.1f CPU-s (renders %.1f): %.0f items/CPU-hour, machinery overhead %.2f %%\n", items,
                   r.cpu_seconds, r.render_cpu_seconds, per_hour, 100 * overhead);
    }
  }
  out["wall_seconds"] = {{"1_worker", wall[0]}, {"2_workers", wall[1]}};
  out["scaling_2_over_1"] = wall[0] / wall[1];
  std::fprintf(stderr, "  2 workers: %.1f s wall against %.1f s: %.2fx the items per second\n", wall[1], wall[0], wall[0] / wall[1]);
  std::filesystem::remove_all(dir);
  return out;
}

BenchRegistration reg("dataset", "Dataset items per CPU-hour, machinery overhead over bare renders, 1 vs 2 workers", run);

}  // namespace
}  // namespace sweep
