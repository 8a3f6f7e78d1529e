// The "psf" benchmark is registered and runs in quick mode, reporting positive times.
#include <catch2/catch.hpp>

#include "renderer/bench.h"

using namespace sweep;

TEST_CASE("psf benchmark runs in quick mode", "[bench][psf]") {
  const BenchInfo* psf = nullptr;
  for (auto& b : bench_list())
    if (b.name == "psf") psf = &b;
  REQUIRE(psf != nullptr);
  BenchOptions o;
  o.quick = true;
  auto r = psf->run(o);
  CHECK(r["disc_ms_min"].get<double>() > 0);
  CHECK(r["bowl_ms_min"].get<double>() > 0);
  CHECK(r["size"] == 64);
}
