// Plastic (diffuse base under a smooth coating): lossless for a white base, Fresnel-weighted
// specular lobe, cosine sampling of the diffuse lobe (chi-square), rendered furnace.
#include <catch2/catch.hpp>

#include "renderer/scattering.h"
#include "tests/renderer/materials/bsdf_util.h"
#include "tests/support/chi2.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("plastic furnace: a white base loses no energy, a grey one stays below 1", "[bsdf][plastic][furnace]") {
  for (double ior : {1.3, 1.5, 2.0}) {
    MaterialPtr white = material_from({{"type", "plastic"}, {"reflectance", 1.0}, {"ior", ior}});
    MaterialPtr grey = material_from({{"type", "plastic"}, {"reflectance", 0.5}, {"ior", ior}});
    for (Vec3 wo : {Vec3{0, 0, 1}, normalize(Vec3{0.6f, 0.3f, 0.5f}), normalize(Vec3{0.9f, 0.f, 0.1f})}) {
      auto w1 = sampled_albedo(*white, wo, 100000);
      // Specular share exactly F(θo): the stratified lobe choice makes it deterministic to 1/N.
      CHECK(w1.delta_fraction == Approx(fresnel_dielectric(wo.z, float(ior))).margin(2e-5));
      // Lossless: F + (1 − F)·R(1 − F̄ᵢ)/(1 − R F̄ᵢ) = 1 at R = 1. Every diffuse sample weighs
      // (1 − Fi)/(η²(1 − F̄ᵢ)), so the mean has a sampling error; 4 standard errors + 1e-4 for
      // the float quadrature of F̄ᵢ.
      INFO("ior " << ior << " wo.z " << wo.z << ": white mean " << w1.mean << " ± " << w1.stderr_);
      CHECK(std::abs(w1.mean - 1) <= 4 * w1.stderr_ + 1e-4);
      auto w2 = sampled_albedo(*grey, wo, 100000);
      double F = fresnel_dielectric(wo.z, float(ior));
      // The diffuse lobe's albedo against a quadrature of eval (only the non-delta part).
      double quad = quadrature_albedo(*grey, wo);
      INFO("grey mean " << w2.mean << " ± " << w2.stderr_ << ", F + quadrature " << F + quad);
      CHECK(std::abs(w2.mean - (F + quad)) <= 4 * w2.stderr_ + 1e-3);
      CHECK(w2.mean < 1);
    }
  }
}

TEST_CASE("plastic diffuse lobe: cosine sampling matches pdf() (chi-square)", "[chi2][bsdf][plastic]") {
  MaterialPtr m = material_from({{"type", "plastic"}, {"reflectance", {0.8, 0.3, 0.1}}, {"ior", 1.5}});
  Pcg32 rng(5);
  TextureContext tc{};
  auto w = wavelengths_at(500);
  for (Vec3 wo : {Vec3{0, 0, 1}, normalize(Vec3{0.5f, 0.5f, -0.4f})}) {
    float F = fresnel_dielectric(std::abs(wo.z), 1.5f);
    Chi2Domain d{-1, 1, 0, 2 * kPi, 20, 40};
    auto r = chi2_test(d, 200000, [&]() -> std::optional<Vec2> {
      // uc above F selects the diffuse lobe; its density conditioned on that choice is pdf/(1 − F).
      float uc = F + (1 - F) * rng.next_float();
      auto s = m->sample(tc, wo, std::min(uc, kOneMinusEpsilon), {rng.next_float(), rng.next_float()}, w);
      if (!s || s->delta) return std::nullopt;
      return direction_to_chi2(s->wi);
    }, integrate_pdf([&](double ct, double phi) { return m->pdf(tc, wo, chi2_to_direction(ct, phi), w) / (1 - F); }));
    INFO("wo.z " << wo.z << ": " << r.summary());
    CHECK(r.p_value > 0.01 / 2);
  }
}

TEST_CASE("white furnace: a white plastic sphere vanishes into the environment", "[furnace][plastic]") {
  auto scene = scene_from(furnace_scene({{"type", "plastic"}, {"reflectance", 1.0}, {"ior", 1.5}}));
  Image img = render_scene(*scene, 64);
  PixelMean pm = centre_mean(img);
  INFO("centre mean " << pm.mean << " ± " << pm.stderr_);
  // As for the diffuse furnace: 4 standard errors + 0.3 % for the D65 white point.
  CHECK(std::abs(pm.mean - 1) <= 4 * pm.stderr_ + 0.003);
}
