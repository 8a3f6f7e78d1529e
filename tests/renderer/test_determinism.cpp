// Renders are deterministic: the same scene and seed give identical pixels for any thread count,
// and a different seed gives different noise.
#include <catch2/catch.hpp>

#include <cstring>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("same scene and seed: identical pixels with 1 and 2 threads", "[determinism]") {
  auto s = load_scene(std::string(SWEEP_SOURCE_DIR) + "/scenes/cornell.json", {"film.resolution=[48,40]"});
  Image one = render_scene(*s, 8, 1, 42), two = render_scene(*s, 8, 2, 42), again = render_scene(*s, 8, 2, 42);
  REQUIRE(one.data.size() == two.data.size());
  CHECK(std::memcmp(one.data.data(), two.data.data(), one.data.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(two.data.data(), again.data.data(), two.data.size() * sizeof(float)) == 0);
  Image other = render_scene(*s, 8, 2, 43);
  CHECK(std::memcmp(one.data.data(), other.data.data(), one.data.size() * sizeof(float)) != 0);
}

TEST_CASE("sweep render writes bit-identical pixels for --threads 1 and 2", "[determinism][cli]") {
  std::string dir = temp_dir("determinism");
  std::string scene = std::string(SWEEP_SOURCE_DIR) + "/scenes/cornell.json";
  auto r1 = run_sweep("render " + scene + " -o " + dir + "/a.exr --spp 4 --threads 1 --quiet --no-preview --set 'film.resolution=[32,32]'");
  auto r2 = run_sweep("render " + scene + " -o " + dir + "/b.exr --spp 4 --threads 2 --quiet --no-preview --set 'film.resolution=[32,32]'");
  REQUIRE(r1.exit_code == 0);
  REQUIRE(r2.exit_code == 0);
  Image a = read_image(dir + "/a.exr"), b = read_image(dir + "/b.exr");
  REQUIRE(a.data.size() == b.data.size());
  CHECK(std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0);
  CHECK(a.metadata.value("sweep:spp", 0) == 4);
  CHECK(a.metadata.value("sweep:sceneHash", std::string()) == b.metadata.value("sweep:sceneHash", std::string()));
}
