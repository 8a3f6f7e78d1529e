// White furnace: a diffuse sphere inside a uniform environment. A convex surface sees only the
// environment, so its exitant radiance is exactly albedo × L_env at every pixel: 1 for albedo 1.
#include <catch2/catch.hpp>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

json furnace(double albedo) {
  return {
      {"film", {{"resolution", {24, 24}}}},
      {"integrator", {{"type", "path"}, {"max_depth", 8}}},
      {"camera", {{"type", "pinhole"}, {"fov", 30}, {"look_at", {{"eye", {0, 0, 4}}, {"target", {0, 0, 0}}}}}},
      {"lights", {{{"type", "environment"}, {"radiance", {1, 1, 1}}}}},
      {"objects", {{{"name", "ball"}, {"shape", {{"type", "sphere"}, {"radius", 1}}},
                    {"material", {{"type", "diffuse"}, {"reflectance", {albedo, albedo, albedo}}}}}}},
  };
}

}  // namespace

TEST_CASE("white furnace: a diffuse sphere of albedo 1 vanishes into the environment", "[furnace]") {
  for (double albedo : {1.0, 0.5}) {
    auto scene = scene_from(furnace(albedo));
    Image img = render_scene(*scene, 64);
    // Classify pixels: all four corners' rays hit the sphere (inside), or none does (outside);
    // pixels on the silhouette mix the two and are left out.
    auto hits = [&](float px, float py) {
      CameraSample cs{{px, py}, {0.5f, 0.5f}, 0.5f};
      Ray r = scene->camera->generate_ray(cs)->ray;
      return bool(intersect_sphere(r.o, r.d, {0, 0, 0}, 1, 0, 1e30f));
    };
    for (int c = 0; c < 3; ++c) {
      double sum[2] = {0, 0}, sum2[2] = {0, 0};
      int n[2] = {0, 0};
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
          int k = int(hits(x, y)) + int(hits(x + 1, y)) + int(hits(x, y + 1)) + int(hits(x + 1, y + 1));
          if (k != 0 && k != 4) continue;
          int cls = k == 4;
          double v = img.at(x, y, c);
          sum[cls] += v;
          sum2[cls] += v * v;
          ++n[cls];
        }
      REQUIRE(n[0] > 50);
      REQUIRE(n[1] > 50);
      for (int cls = 0; cls < 2; ++cls) {
        double mean = sum[cls] / n[cls], sd = std::sqrt(std::max(0.0, sum2[cls] / n[cls] - mean * mean));
        double expected = cls == 1 ? albedo : 1.0;
        INFO("albedo " << albedo << " channel " << c << (cls ? " sphere" : " background") << ": mean " << mean
                       << ", pixel sd " << sd << ", n " << n[cls]);
        // Per-pixel noise comes from the four sampled wavelengths (the D65 environment's colour is
        // estimated per sample) and from MIS between light and BSDF samples; the mean over n pixels
        // must lie within 4 standard errors, plus 0.3 % for the white point of the CIE tables
        // against the sRGB matrix (D65 integrates to (0.9505, 1, 1.0888); the film's white is within
        // 2e-5 of the matrix's with the 1 nm tables, 2.2e-4 with the 5 nm ones). A missing cosine, a
        // wrong MIS weight or a π error moves the mean by far more than that.
        CHECK(std::abs(mean - expected) <= 4 * sd / std::sqrt(n[cls]) + 0.003);
        // 64 spp of stratified samples: pixel noise well under 5 % (measured ≈ 1-2 %).
        CHECK(sd < 0.05);
      }
    }
  }
}
