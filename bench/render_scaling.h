// Pieces of `sweep bench render` shared by its files: peak memory, bare Embree's time for a ray
// count, and the sweep of how a render's cost grows (triangles, resolution, spp, object motion).
#pragma once
#include <cstdint>

#include "bench/bench.h"
#include "renderer/scene.h"

namespace sweep {

double peak_rss_mb();  // getrusage's ru_maxrss, MB
// Seconds bare Embree (rtcIntersect1 on diffuse random walks) takes for `n_rays` rays of `scene`.
double bare_embree_seconds(const Scene& scene, uint64_t n_rays, int threads);
nlohmann::json render_scaling(const BenchOptions& o, int threads);

}  // namespace sweep
