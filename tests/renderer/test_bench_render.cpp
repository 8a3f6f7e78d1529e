// `sweep bench render --quick` runs and its JSON holds every figure the README quotes: the filters'
// costs, the pbrt scene, the ray-rate ratio, the speed-up, memory and the scaling sweep. Timings
// are not checked (speed goals live in the benchmark), only the accounting: ray counts per sample
// that a Cornell room at max depth 5 must give (between 1 and 12, camera and shadow rays), the
// mesh's triangle counts as built, and cost ratios that are positive and finite.
#include <catch2/catch.hpp>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("render benchmark runs in quick mode and reports filters, the pbrt scene and the scaling sweep", "[bench][render]") {
  CliResult r = run_sweep("bench render --quick --threads 2");
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out)["render"];
  INFO(j.dump(1));
  for (const char* f : {"box", "tent", "gaussian", "gaussian_pbrt", "mitchell", "lanczos"}) {
    double c = j["filters"][f]["cost_over_box"].get<double>();
    CHECK(c > 0);
    CHECK(std::isfinite(c));
  }
  CHECK(j["rays_per_camera_sample"].get<double>() > 1);
  CHECK(j["rays_per_camera_sample"].get<double>() < 12);
  CHECK(j["pbrt_scene"]["rays_per_camera_sample"].get<double>() > 1);
  CHECK(j["pbrt_scene"]["camera_samples_per_cpu_second"].get<double>() > 0);
  CHECK(j["path_tracer_over_embree_ray_rate"].get<double>() > 0);
  const json& tri = j["scaling"]["triangles"]["rows"];
  REQUIRE(tri.size() == 2);
  // The UV sphere asked for 1e3 and 1e4 triangles: 16 rings give 960, 50 rings give 9800.
  CHECK(tri[0]["triangles"].get<int>() == 960);
  CHECK(tri[1]["triangles"].get<int>() == 9800);
  CHECK(j["scaling"]["resolution"].size() == 2);
  CHECK(j["scaling"]["spp"].size() == 2);
  CHECK(j["scaling"]["motion"].size() == 3);
  CHECK(j["scaling"]["motion"][0]["cost_over_static"].get<double>() == 1.0);
}

TEST_CASE("render benchmark's --filter picks one filter, and refuses a name it does not know", "[bench][render]") {
  CliResult r = run_sweep("bench render --quick --threads 2 --filter mitchell");
  REQUIRE(r.exit_code == 0);
  json f = json::parse(r.out)["render"]["filters"];
  CHECK(f.size() == 2);  // box and mitchell
  CHECK(f.contains("mitchell"));
  CliResult bad = run_sweep("bench render --quick --filter bicubic");
  CHECK(bad.exit_code == 2);
}
