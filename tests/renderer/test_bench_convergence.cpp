// `sweep bench convergence --quick` runs (a 96² crop of the textured plane at 16-256 spp), prints a
// noise line per camera and sample count and a rate line per camera, and its JSON holds the
// figures the README quotes. Renders are deterministic, so the rate is too: on this crop between 64
// and 256 spp it is 0.761 (bowl) and 0.781 (disc) with aimed lens-time sampling, 0.670 and 0.672
// without, and 0.607 for the thin lens; padded camera dimensions gave 0.49-0.51 (measured while
// the environment was still light-sampled), and 0.56 separates them. Aiming must gain at least
// 0.05 in rate and lower the noise at 256 spp (3.32e-3 against 4.45e-3 for the bowl).
#include <catch2/catch.hpp>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("convergence benchmark runs in quick mode and prints its lines", "[bench][convergence][slow_sanitized]") {
  CliResult r = run_sweep("bench convergence --quick --threads 2");
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out)["convergence"];
  for (const char* cam : {"bowl", "disc", "bowl_unaimed", "disc_unaimed", "thin_lens"}) {
    const bool aimed = std::string(cam) == "bowl" || std::string(cam) == "disc";
    INFO(cam << "\n" << r.err);
    CHECK(r.err.find(std::string("  ") + cam) != std::string::npos);
    const json& c = j[cam];
    REQUIRE(c["rows"].size() == 3);
    for (int i = 0; i < 3; ++i) {
      CHECK(c["rows"][i]["spp"] == (16 << (2 * i)));
      CHECK(c["rows"][i]["noise"].get<double>() > 0);
      CHECK(c["rows"][i]["cpu_seconds"].get<double>() > 0);
      // Direct light from a uniform environment is found by BSDF sampling alone: one camera ray
      // and one BSDF ray a sample. An aimed pixel adds its central ray (1/spp a sample) and skips
      // the samples of weight 0.
      const double rays = c["rows"][i]["rays_per_sample"].get<double>();
      if (aimed) {
        CHECK(rays <= 2.0 + 1.0 / (16 << (2 * i)) + 1e-6);
        CHECK(rays > 1.5);
      } else {
        CHECK(rays == Approx(2.0).margin(1e-6));
      }
    }
    CHECK(c["fitted_rate"].get<double>() > 0.56);
    CHECK(c["cpu_seconds_to_1e-3_384x384"].get<double>() > 0);
  }
  for (const char* cam : {"bowl", "disc"}) {
    const std::string plain = std::string(cam) + "_unaimed";
    INFO(cam);
    CHECK(j[cam]["fitted_rate"].get<double>() > j[plain]["fitted_rate"].get<double>() + 0.05);
    CHECK(j[cam]["rows"][2]["noise"].get<double>() < 0.9 * j[plain]["rows"][2]["noise"].get<double>());
  }
  CHECK(r.err.find("rate N^-") != std::string::npos);
}
