#include "renderer/render.h"

#include <chrono>
#include <ctime>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "renderer/base/film.h"
#include "renderer/base/integrator.h"

namespace sweep {
namespace {

constexpr int kTile = 16;

// What pixel (x, y) is aimed at (renderer/base/camera.h, LensTimeAim): the point its central ray
// (pixel centre, lens centre, mid-exposure) hits, with that point's velocity. A pure
// function of the pixel, so the render stays the same for any thread count; one ray a pixel.
std::optional<LensTimeAim> pixel_aim(const Scene& scene, int x, int y, TraceStats& stats) {
  const auto cr = scene.camera->central_ray({x + 0.5f, y + 0.5f}, 0.5f);
  if (!cr) return std::nullopt;
  SurfaceHit hit;
  ++stats.rays;
  if (!scene.accel.intersect(cr->ray, hit)) return std::nullopt;
  const SceneObject& obj = scene.object(hit.object);
  Vec3 v{0, 0, 0};
  if (obj.instanced && !obj.motion.is_static())
    v = obj.motion.velocity(obj.motion.at(0.5f).inverse().point(hit.p), scene.camera->exposure());
  return scene.camera->aim(hit.p, v);
}

}  // namespace

RenderResult render(const Scene& scene, const RenderOptions& opts) {
  RenderResult res;
  const FilmSettings& film = scene.film;
  res.spp = opts.spp > 0 ? opts.spp : scene.spp;
  res.seed = opts.seed ? *opts.seed : scene.seed;
  // Seeds go into EXR headers as doubles, exact up to 2^53 (the CLI and scene loader check too).
  if (res.seed > (uint64_t(1) << 53)) throw InputError("seed " + std::to_string(res.seed) + " out of range: at most 2^53");
  res.threads = opts.threads > 0 ? opts.threads : tbb::info::default_concurrency();
  const Integrator& integ = *scene.integrator;
  const Film& film_plugin = *scene.film_plugin;
  const int n_aov = int(integ.aov_channels().size());
  res.image = Image(film.width, film.height, film_plugin.channels(integ));

  const int tiles_x = (film.width + kTile - 1) / kTile, tiles_y = (film.height + kTile - 1) / kTile;
  const int n_tiles = tiles_x * tiles_y;
  std::atomic<int> tiles_done{0};
  std::mutex stats_mutex;
  std::atomic<uint64_t> nonfinite{0};

  auto t0 = std::chrono::steady_clock::now();
  std::clock_t c0 = std::clock();
  std::atomic<bool> finished{false};
  std::thread monitor;
  if (opts.progress) {
    try {
      monitor = std::thread([&] {
        while (!finished.load()) {
          opts.progress(double(tiles_done.load()) / n_tiles);
          for (int i = 0; i < 10 && !finished.load(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      });
    } catch (const std::system_error& e) {
      // No room for the thread's stack (an address-space limit): memory, as any allocation.
      if (e.code() == std::errc::resource_unavailable_try_again || e.code() == std::errc::not_enough_memory) throw std::bad_alloc();
      throw;
    }
  }
  // Stops and joins the monitor however the render ends: an exception from a worker (an
  // allocation, a plugin) must reach the caller, not std::terminate on a joinable thread.
  struct MonitorGuard {
    std::atomic<bool>& finished;
    std::thread& monitor;
    ~MonitorGuard() {
      finished = true;
      if (monitor.joinable()) monitor.join();
    }
  } monitor_guard{finished, monitor};

  const bool aims = scene.camera->aims_samples();
  const Sampler sampler_prototype(res.spp, res.seed);  // its permutation table is shared by the copies
  // More threads than cores is the caller's choice (--threads 64): TBB would otherwise cap the
  // arena at the core count and print a three-line warning to stderr, even under --quiet.
  std::optional<tbb::global_control> allow_threads;
  if (res.threads > tbb::info::default_concurrency())
    allow_threads.emplace(tbb::global_control::max_allowed_parallelism, size_t(res.threads));
  tbb::task_arena arena(res.threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& range) {
      set_embree_thread_flags();
      TraceStats local;
      uint64_t local_nonfinite = 0;
      Sampler sampler = sampler_prototype;
      std::vector<float> aov(n_aov);
      auto acc = film_plugin.make_accumulator(res.spp, n_aov);
      for (int tile = range.begin(); tile != range.end(); ++tile) {
        int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
        for (int y = y0; y < std::min(y0 + kTile, film.height); ++y) {
          if (opts.cancel && opts.cancel->load(std::memory_order_relaxed)) return;
          for (int x = x0; x < std::min(x0 + kTile, film.width); ++x) {
            acc->reset();
            const std::optional<LensTimeAim> aim = aims ? pixel_aim(scene, x, y, local) : std::nullopt;
            for (int s = 0; s < res.spp; ++s) {
              sampler.start_pixel_sample(x, y, s);
              CameraDimensions u = sampler.camera_dimensions(aim.has_value());
              SampledWavelengths w = SampledWavelengths::sample_visible(u.wavelength);
              // The offset is importance-sampled from the filter and carries its weight f/p
              // (renderer/pixel_filter.h); the pixel is the weighted mean of its samples.
              const FilterSample fs = film.filter.sample(u.film);
              CameraSample cs{{x + 0.5f + fs.offset.x, y + 0.5f + fs.offset.y}, u.lens, u.time, aim ? &*aim : nullptr};
              auto cr = scene.camera->generate_ray(cs);
              ++local.camera_rays;
              if (!cr) {
                acc->add_dropped(fs.weight);
                continue;
              }
              if (cr->lens_time_weight == 0) {  // an aimed sample's image point that no lens-time point reaches
                acc->add_dropped(fs.weight, 0);
                continue;
              }
              std::fill(aov.begin(), aov.end(), 0.f);
              SampledSpectrum L = integ.Li(scene, cr->ray, w, sampler, local, aov);
              L *= cr->weight;
              if (!L.is_finite()) {
                ++local_nonfinite;
                acc->add_dropped(fs.weight, fs.weight * cr->lens_time_weight);
                continue;
              }
              acc->add(L, w, fs.weight);
              acc->add_aov(aov, fs.weight * cr->lens_time_weight);
            }
            // Non-finite samples are dropped but their weight still counts in the mean, so they
            // bias towards 0 rather than brightening the pixel; their number is reported.
            film_plugin.write_pixel(x, y, *acc, res.image);
          }
        }
        tiles_done.fetch_add(1);
      }
      nonfinite += local_nonfinite;
      std::lock_guard<std::mutex> lock(stats_mutex);
      res.stats.add(local);
    });
  });
  finished = true;
  if (monitor.joinable()) monitor.join();
  if (opts.cancel && opts.cancel->load()) throw RenderCancelled();
  if (opts.progress) opts.progress(1.0);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.cpu_seconds = double(std::clock() - c0) / CLOCKS_PER_SEC;
  res.nonfinite_samples = nonfinite.load();
  res.samples = uint64_t(film.width) * film.height * res.spp;
  return res;
}

}  // namespace sweep
