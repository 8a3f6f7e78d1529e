// `sweep psf --from-scene` derives A, w, T, the bokeh, s and m from a scene through the camera's
// dictionary: its PSF must equal the one written with those numbers given explicitly.
#include <catch2/catch.hpp>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("sweep psf --from-scene equals the PSF of the dictionary's numbers", "[psf][cli]") {
  std::string dir = temp_dir("from_scene");
  std::string scene = std::string(SWEEP_SOURCE_DIR) + "/scenes/point_source.json";
  // Every bokeh type with parameters (their describe() adds derived keys that must not be read back).
  struct Case {
    std::string sets, spec;
  };
  for (const Case& c : {Case{"--set camera.bokeh.type=bowl", "bowl"},
                        Case{"--set 'camera.bokeh={\"type\":\"clipped_bowl\",\"alpha\":0.5}'", "clipped_bowl:0.5"},
                        Case{"--set 'camera.bokeh={\"type\":\"polygon\",\"blades\":5}'", "polygon:5"}}) {
    auto a = run_sweep("psf --from-scene " + scene + " --object point --set objects[0].placement.s=0.25 " +
                       "--set 'objects[0].placement.m=[10,-20]' " + c.sets + " --size 81 -o " + dir + "/a.exr");
    INFO(c.spec << ": " << a.err);
    REQUIRE(a.exit_code == 0);
    // The scene's camera: A = 100, w = 1, T = 1 (tests/camera/test_focus_sweep.cpp checks that).
    auto b = run_sweep("psf --bokeh " + c.spec + " --A 100 --w 1 --T 1 --s 0.25 --m 10,-20 --size 81 -o " + dir + "/b.exr");
    REQUIRE(b.exit_code == 0);
    Image ia = read_image(dir + "/a.exr"), ib = read_image(dir + "/b.exr");
    double diff = 0, sum = 0;
    for (size_t i = 0; i < ia.data.size(); ++i) {
      diff += std::abs(ia.data[i] - ib.data[i]);
      sum += ib.data[i];
    }
    // The dictionary's A, s and m come out of float geometry (A = 100.000005, m within 2e-5
    // relative): the PSFs agree to 1e-4 in L1.
    CHECK(diff / sum < 1e-4);
  }
  auto bad = run_sweep("psf --from-scene " + scene + " --object nobody -o " + dir + "/c.exr");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("no object named \"nobody\"") != std::string::npos);
}
