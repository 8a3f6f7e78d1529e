// Thin sheet (alpha cut-out): pass-through probability 1 − α straight through as a delta event,
// the inner lobe scaled by α, and a rendered sheet that lets the environment through.
#include <catch2/catch.hpp>

#include "tests/renderer/materials/bsdf_util.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("thin_sheet passes 1 - alpha straight through and scales the inner lobe by alpha", "[bsdf][thin_sheet]") {
  const double alpha = 0.3;
  MaterialPtr m = material_from({{"type", "thin_sheet"}, {"alpha", alpha},
                                 {"material", {{"type", "diffuse"}, {"reflectance", 0.8}}}});
  CHECK_FALSE(m->is_delta());
  TextureContext tc{};
  auto w = wavelengths_at(550);
  Vec3 wo = normalize(Vec3{0.3f, 0.4f, 0.8f});
  Pcg32 rng(9);
  const int n = 40000;
  int passed = 0;
  for (int i = 0; i < n; ++i) {
    auto s = m->sample(tc, wo, rng.next_float(), {rng.next_float(), rng.next_float()}, w);
    REQUIRE(s);
    if (s->delta) {
      ++passed;
      CHECK(s->wi.x == -wo.x);
      CHECK(s->wi.z == -wo.z);
      CHECK(s->f[0] * std::abs(s->wi.z) / s->pdf == Approx(1));  // the path continues unchanged
    } else {
      CHECK(s->pdf == Approx(m->pdf(tc, wo, s->wi, w)).epsilon(1e-5));
      CHECK(s->f[0] == Approx(alpha * 0.8 * kInvPi).epsilon(1e-5));
    }
  }
  // Binomial, 4 standard deviations.
  CHECK(std::abs(double(passed) / n - (1 - alpha)) <= 4 * std::sqrt(alpha * (1 - alpha) / n));
  auto est = sampled_albedo(*m, wo, 50000);
  CHECK(est.mean == Approx(1 - alpha + alpha * 0.8).margin(4 * est.stderr_ + 1e-4));
}

TEST_CASE("a thin sheet in a uniform environment shows (1 - alpha) L + alpha R L", "[furnace][thin_sheet]") {
  // A quad filling the view; behind it the environment (radiance 1). Pass-through samples must go
  // on and find the environment: 0.75·1 + 0.25·0.5 = 0.875. A pass-through that ended the path
  // would give 0.125, one that dropped the light 0.75 ± noise.
  json scene = {
      {"film", {{"resolution", {16, 16}}}},
      {"integrator", {{"type", "path"}, {"max_depth", 4}}},
      {"camera", {{"type", "pinhole"}, {"fov", 20}, {"look_at", {{"eye", {0, 0, 3}}, {"target", {0, 0, 0}}}}}},
      {"lights", {{{"type", "environment"}, {"radiance", {1, 1, 1}}}}},
      {"objects", {{{"name", "sheet"},
                    {"shape", {{"type", "quad"}, {"corner", {-2, -2, 0}}, {"edge1", {4, 0, 0}}, {"edge2", {0, 4, 0}}}},
                    {"material", {{"type", "thin_sheet"}, {"alpha", 0.25},
                                  {"material", {{"type", "diffuse"}, {"reflectance", 0.5}}}}}}}},
  };
  Image img = render_scene(*scene_from(scene), 32);
  PixelMean pm = centre_mean(img, 8);
  INFO("mean " << pm.mean << " ± " << pm.stderr_);
  CHECK(std::abs(pm.mean - 0.875) <= 4 * pm.stderr_ + 0.003);
}
