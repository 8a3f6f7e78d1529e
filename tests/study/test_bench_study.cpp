// `sweep bench compare --quick` and `sweep bench dataset --quick` run and their JSON holds the
// figures the README quotes. Renders are deterministic, so the MC noise and its rate are too;
// the bounds below are wide of the measured values (stated) yet fail if the two-seed noise or
// the accounting were broken (noise 0 or rising with spp, overhead negative).
#include <catch2/catch.hpp>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("compare benchmark runs in quick mode: CPU-s, MC noise falling with spp, spp to 1e-3", "[bench][compare][slow_sanitized]") {
  CliResult r = run_sweep("bench compare --quick --threads 2");
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out)["compare"];
  for (const char* cam : {"normal", "disc", "bowl", "clipped_bowl"}) {
    INFO(cam << "\n" << r.err);
    const json& c = j[cam];
    CHECK(c["cpu_seconds"].get<double>() > 0);
    // 8 -> 32 spp on the 128² crop: the noise falls (measured rates 0.5-0.7).
    CHECK(c["mc_noise"].get<double>() < c["mc_noise_quarter_spp"].get<double>());
    CHECK(c["rate"].get<double>() > 0.3);
    CHECK(c["spp_to_1e-3"].get<double>() > 32);
  }
}

TEST_CASE("dataset benchmark runs in quick mode: items per CPU-hour, overhead, worker scaling", "[bench][dataset][slow_sanitized]") {
  CliResult r = run_sweep("bench dataset --quick --threads 2");
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out)["dataset"];
  INFO(r.err);
  CHECK(j["items_per_cpu_hour"].get<double>() > 0);
  CHECK(j["machinery_overhead"].get<double>() > 0);  // the PSFs and I/O cost something
  CHECK(j["render_cpu_seconds"].get<double>() < j["cpu_seconds"].get<double>());
  CHECK(j["scaling_2_over_1"].get<double>() > 0.3);
}
