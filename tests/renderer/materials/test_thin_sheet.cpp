// Thin sheet (alpha cut-out): pass-through probability 1 − α straight through as a delta event,
// the inner lobe scaled by α, a rendered sheet that lets the environment through, and light
// sampling through the holes.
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
  CHECK(m->pass_through(tc, w) == Approx(1 - alpha));  // what shadow rays see
  auto est = sampled_albedo(*m, wo, 50000);
  CHECK(est.mean == Approx(1 - alpha + alpha * 0.8).margin(4 * est.stderr_ + 1e-4));
}

TEST_CASE("a cut-out inside a cut-out: shadow rays see the holes that sampling passes through", "[bsdf][thin_sheet]") {
  // Outer α = 0.5 around inner α = 0.4: a ray passes with probability 0.5 + 0.5 · 0.6 = 0.8, and
  // pass_through() (the shadow rays' weight) must say the same, or light sampling and BSDF
  // sampling would disagree about the same path.
  MaterialPtr m = material_from({{"type", "thin_sheet"}, {"alpha", 0.5},
                                 {"material", {{"type", "thin_sheet"}, {"alpha", 0.4}}}});
  TextureContext tc{};
  auto w = wavelengths_at(550);
  Vec3 wo = normalize(Vec3{0.1f, -0.2f, 0.9f});
  Pcg32 rng(10);
  const int n = 40000;
  int passed = 0;
  for (int i = 0; i < n; ++i) {
    auto s = m->sample(tc, wo, rng.next_float(), {rng.next_float(), rng.next_float()}, w);
    if (s && s->pass_through) ++passed;
  }
  CHECK(m->pass_through(tc, w) == Approx(0.8));
  CHECK(std::abs(double(passed) / n - 0.8) <= 4 * std::sqrt(0.8 * 0.2 / n));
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

TEST_CASE("thin_sheet alpha can be a texture (a checker mask)", "[bsdf][thin_sheet][texture]") {
  MaterialPtr m = material_from({{"type", "thin_sheet"},
                                 {"alpha", {{"texture", "checker"}, {"color0", 0.0}, {"color1", 1.0}, {"scale", 2}}}});
  auto w = wavelengths_at(550);
  Vec3 wo{0, 0, 1};
  Pcg32 rng(2);
  for (int i = 0; i < 200; ++i) {
    float uc = rng.next_float();
    // Square (0,0) has alpha 0: always through; square (1,0) alpha 1: never.
    auto hole = m->sample(TextureContext{{}, {0.2f, 0.2f}}, wo, uc, {0.3f, 0.6f}, w);
    auto solid = m->sample(TextureContext{{}, {0.7f, 0.2f}}, wo, uc, {0.3f, 0.6f}, w);
    REQUIRE(hole);
    REQUIRE(solid);
    CHECK(hole->delta);
    CHECK(hole->wi.z == -1);
    CHECK_FALSE(solid->delta);
  }
  CHECK(m->eval(TextureContext{{}, {0.2f, 0.2f}}, wo, {0, 0, 1}, w)[0] == 0);
  CHECK(m->eval(TextureContext{{}, {0.7f, 0.2f}}, wo, {0, 0, 1}, w)[0] == Approx(0.5 * kInvPi));
}

TEST_CASE("light reaches a floor through a cut-out sheet by light sampling: (1 - alpha) of the unshaded floor", "[thin_sheet][render]") {
  // A small quad light at y = 1 shines down on a diffuse floor at y = 0; a wide sheet (α = 0.25,
  // black where solid) hangs between them at y = 0.5, and the camera under it looks at the floor.
  // With nothing else in the scene the floor's radiance is its direct light times 1 − α = 0.75,
  // at any max_depth. The sheet's holes must (1) let shadow rays through weighted by 1 − α and
  // (2) not be bounces that reset MIS: blocked shadow rays give 0.75·(BSDF share only) at
  // max_depth 1, and a pass-through treated as specular double-counts (ratio above 0.75).
  auto scene_json = [](bool with_sheet, int max_depth) {
    json objects = {
        {{"name", "floor"},
         {"shape", {{"type", "quad"}, {"corner", {-3, 0, 3}}, {"edge1", {6, 0, 0}}, {"edge2", {0, 0, -6}}}},
         {"material", {{"type", "diffuse"}, {"reflectance", 0.5}}}},
        {{"name", "lamp"},
         {"shape", {{"type", "quad"}, {"corner", {-0.1, 1, -0.1}}, {"edge1", {0.2, 0, 0}}, {"edge2", {0, 0, 0.2}}}},
         {"emission", {{"radiance", {20, 20, 20}}}}}};
    if (with_sheet)
      objects.push_back({{"name", "sheet"},
                         {"shape", {{"type", "quad"}, {"corner", {-3, 0.5, -3}}, {"edge1", {6, 0, 0}}, {"edge2", {0, 0, 6}}}},
                         {"material", {{"type", "thin_sheet"}, {"alpha", 0.25},
                                       {"material", {{"type", "diffuse"}, {"reflectance", 0.0}}}}}});
    return json{{"film", {{"resolution", {24, 24}}}},
                {"integrator", {{"type", "path"}, {"max_depth", max_depth}}},
                {"camera", {{"type", "pinhole"}, {"fov", 10}, {"look_at", {{"eye", {0, 0.3, 1.5}}, {"target", {0, 0, 0}}}}}},
                {"objects", objects}};
  };
  for (int max_depth : {1, 5}) {
    PixelMean open = centre_mean(render_scene(*scene_from(scene_json(false, max_depth)), 256), 6);
    PixelMean sheet = centre_mean(render_scene(*scene_from(scene_json(true, max_depth)), 256), 6);
    double ratio = sheet.mean / open.mean;
    // The standard error of the ratio from both means' (pixel-to-pixel spread, which here is mostly
    // Monte Carlo noise plus a little lighting gradient, so it overstates the error).
    double sigma = ratio * std::sqrt(sqr(sheet.stderr_ / sheet.mean) + sqr(open.stderr_ / open.mean));
    INFO("max_depth " << max_depth << ": open " << open.mean << " ± " << open.stderr_ << ", sheet " << sheet.mean << " ± "
                      << sheet.stderr_ << ", ratio " << ratio << " ± " << sigma);
    CHECK(std::abs(ratio - 0.75) <= 4 * sigma + 0.005);
    // Light sampling through the holes keeps the noise of the open floor: found by BSDF sampling
    // alone (the small lamp subtends ~0.04 sr) the sheet's relative spread would be several times larger.
    CHECK(sheet.stderr_ / sheet.mean <= 1.5 * open.stderr_ / open.mean + 0.002);
  }
}

TEST_CASE("sky light through a cut-out sheet at the last bounce: (1 - alpha) of the open floor", "[thin_sheet][render]") {
  // The previous test's small lamp gives BSDF sampling almost no MIS weight; a uniform sky gives it
  // most of it (cos θ/π against 1/4π). A floor (reflectance 0.5) under a sheet of α = 0.25 that is
  // black where solid and spans ±100 m at 0.5 m (it hides all but 3e-5 of the cosine-weighted sky)
  // must show 0.75 of the open floor's 0.5 at max_depth 1 and 2: the BSDF-sampled ray that meets a
  // hole after the last bounce must still go through, or the sky's BSDF share (~80 %) is lost.
  auto scene_json = [](bool with_sheet, int max_depth) {
    json objects = {{{"name", "floor"},
                     {"shape", {{"type", "quad"}, {"corner", {-100, 0, 100}}, {"edge1", {200, 0, 0}}, {"edge2", {0, 0, -200}}}},
                     {"material", {{"type", "diffuse"}, {"reflectance", 0.5}}}}};
    if (with_sheet)
      objects.push_back({{"name", "sheet"},
                         {"shape", {{"type", "quad"}, {"corner", {-100, 0.5, -100}}, {"edge1", {200, 0, 0}}, {"edge2", {0, 0, 200}}}},
                         {"material", {{"type", "thin_sheet"}, {"alpha", 0.25},
                                       {"material", {{"type", "diffuse"}, {"reflectance", 0.0}}}}}});
    return json{{"film", {{"resolution", {24, 24}}}},
                {"integrator", {{"type", "path"}, {"max_depth", max_depth}}},
                {"camera", {{"type", "pinhole"}, {"fov", 10}, {"look_at", {{"eye", {0, 0.3, 1.5}}, {"target", {0, 0, 0}}}}}},
                {"lights", {{{"type", "environment"}, {"radiance", {1, 1, 1}}}}},
                {"objects", objects}};
  };
  for (int max_depth : {1, 2}) {
    PixelMean open = centre_mean(render_scene(*scene_from(scene_json(false, max_depth)), 64), 6);
    PixelMean sheet = centre_mean(render_scene(*scene_from(scene_json(true, max_depth)), 64), 6);
    INFO("max_depth " << max_depth << ": open " << open.mean << " ± " << open.stderr_ << ", sheet " << sheet.mean << " ± "
                      << sheet.stderr_);
    CHECK(std::abs(open.mean - 0.5) <= 4 * open.stderr_ + 0.003);  // the furnace value R · L
    CHECK(std::abs(sheet.mean - 0.375) <= 4 * sheet.stderr_ + 0.003);
  }
}
