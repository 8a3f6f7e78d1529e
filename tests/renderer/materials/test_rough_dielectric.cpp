// Rough dielectric (Walter et al. 2007): sampling against pdf() over the whole sphere
// (chi-square), sample/eval/pdf consistency, reciprocity-free energy checks: the sampled albedo
// (with the 1/η² of radiance undone) equals a quadrature of eval and stays ≤ 1, approaching the
// smooth dielectric's R + T = 1 as α → 0.
#include <catch2/catch.hpp>

#include "tests/renderer/materials/bsdf_util.h"
#include "tests/support/chi2.h"

using namespace sweep;
using namespace sweep::test;

namespace {

constexpr double kAlpha = 0.01 / 5;  // 1 % overall over the chi-square runs here

// ∫ f |cos θi| (× η'² for transmission) dωi by the midpoint rule in (cos θ, φ).
double quadrature_energy(const Material& m, Vec3 wo, float eta, int nt, int np) {
  SampledWavelengths w = wavelengths_at(550);
  double sum = 0;
  for (int i = 0; i < nt; ++i) {
    double ct = -1 + 2 * (i + 0.5) / nt, st = std::sqrt(std::max(0.0, 1 - ct * ct));
    double undo = ct * wo.z < 0 ? sqr(wo.z > 0 ? eta : 1 / eta) : 1;
    for (int j = 0; j < np; ++j) {
      double phi = 2 * kPiD * (j + 0.5) / np;
      Vec3 wi{float(st * std::cos(phi)), float(st * std::sin(phi)), float(ct)};
      sum += m.eval({}, wo, wi, w)[0] * std::abs(ct) * undo;
    }
  }
  return sum * (2.0 / nt) * (2 * kPiD / np);
}

}  // namespace

TEST_CASE("rough dielectric: sampling matches pdf() on both sides (chi-square)", "[chi2][bsdf][rough_dielectric]") {
  struct Case {
    double alpha;
    Vec3 wo;
  } cases[] = {
      // (Not head-on: the refracted lobe then sits at the pole, narrower than a (cos θ, φ) bin.)
      {0.3, normalize(Vec3{0.8f, 0.1f, 0.6f})},
      {0.3, normalize(Vec3{0.6f, 0.2f, 0.5f})},
      {0.5, normalize(Vec3{0.3f, -0.4f, -0.6f})},  // from inside
      {0.2, normalize(Vec3{0.7f, 0.f, -0.7f})},     // from inside, near the critical angle
      {0.7, normalize(Vec3{-0.9f, 0.2f, 0.2f})},
  };
  int which = 0;
  for (auto& c : cases) {
    MaterialPtr m = material_from({{"type", "rough_dielectric"}, {"ior", 1.5}, {"roughness", c.alpha}});
    Pcg32 rng(200 + which++);
    auto w = wavelengths_at(550);
    int mismatches = 0;
    Chi2Domain d{-1, 1, 0, 2 * kPi, 40, 80};
    auto r = chi2_test(d, 400000, [&]() -> std::optional<Vec2> {
      auto s = m->sample({}, c.wo, rng.next_float(), {rng.next_float(), rng.next_float()}, w);
      if (!s) return std::nullopt;
      if (std::abs(s->pdf - m->pdf({}, c.wo, s->wi, w)) > 1e-3f * s->pdf) ++mismatches;
      if (std::abs(s->f[0] - m->eval({}, c.wo, s->wi, w)[0]) > 1e-3f * s->f[0]) ++mismatches;
      return direction_to_chi2(s->wi);
    }, integrate_pdf([&](double ct, double phi) { return m->pdf({}, c.wo, chi2_to_direction(ct, phi), w); }, 12));
    INFO("alpha " << c.alpha << " wo.z " << c.wo.z << ": " << r.summary());
    CHECK(mismatches == 0);
    CHECK(r.p_value > kAlpha);
  }
}

TEST_CASE("rough dielectric furnace: energy <= 1, sampled = quadrature, -> 1 as roughness -> 0", "[bsdf][rough_dielectric][furnace]") {
  const float eta = 1.5f;
  for (double a : {0.05, 0.3, 0.6}) {
    MaterialPtr m = material_from({{"type", "rough_dielectric"}, {"ior", eta}, {"roughness", a}});
    // Oblique only, for the quadrature's sake (see the chi-square test).
    for (Vec3 wo : {normalize(Vec3{0.6f, 0.1f, 0.5f}), normalize(Vec3{0.9f, 0.2f, 0.3f}), normalize(Vec3{0.3f, 0.3f, -0.8f})}) {
      auto est = sampled_albedo(*m, wo, 200000, 550, [](const BsdfSample& s) { return double(s.eta) * s.eta; });
      double quad = quadrature_energy(*m, wo, eta, a < 0.1 ? 4000 : 800, a < 0.1 ? 200 : 400);
      INFO("alpha " << a << " wo.z " << wo.z << ": sampled " << est.mean << " ± " << est.stderr_ << ", quadrature " << quad);
      CHECK(est.mean <= 1 + 4 * est.stderr_);
      // 4 standard errors + 1 % for the midpoint rule on the peaked lobes.
      CHECK(std::abs(est.mean - quad) <= 4 * est.stderr_ + 0.01 * quad);
      // Nearly smooth: the masking loss is small, so R + T ≈ 1.
      if (a == 0.05) CHECK(est.mean > 0.97);
    }
  }
}

TEST_CASE("light sampling reaches through a rough glass sheet (direct lighting = quadrature of eval)", "[rough_dielectric][render]") {
  // A rough glass quad tilted 50° from the view, a uniform environment of radiance 1 on both
  // sides, direct lighting only: each pixel is ∫ f |cos θi| dωi (1/η² included), light sampling
  // and BSDF sampling combined by MIS. Were transmitted light directions refused for light
  // sampling, the MIS-weighted BSDF samples alone would leave the transmitted part ~halved.
  const float t = 50 * kPi / 180;
  const Vec3 e1{4, 0, 0}, e2{0, 4 * std::cos(t), -4 * std::sin(t)};
  json scene = {
      {"film", {{"resolution", {8, 8}}}},
      {"integrator", {{"type", "path"}, {"max_depth", 1}}},
      {"camera", {{"type", "pinhole"}, {"fov", 2}, {"look_at", {{"eye", {0, 0, 3}}, {"target", {0, 0, 0}}}}}},
      {"lights", {{{"type", "environment"}, {"radiance", {1, 1, 1}}}}},
      {"objects", {{{"name", "sheet"},
                    {"shape", {{"type", "quad"}, {"corner", {-2, -e2.y / 2, -e2.z / 2}}, {"edge1", {e1.x, e1.y, e1.z}}, {"edge2", {e2.x, e2.y, e2.z}}}},
                    {"material", {{"type", "rough_dielectric"}, {"ior", 1.5}, {"roughness", 0.3}}}}}},
  };
  Image img = render_scene(*scene_from(scene), 256);
  PixelMean pm = centre_mean(img, 4);
  MaterialPtr m = material_from({{"type", "rough_dielectric"}, {"ior", 1.5}, {"roughness", 0.3}});
  double expected = quadrature_albedo(*m, {std::sin(t), 0, std::cos(t)}, 550, 800, 400);
  INFO("pixels " << pm.mean << " ± " << pm.stderr_ << ", quadrature " << expected);
  // 4 standard errors, 1 % quadrature, 0.3 % white point.
  CHECK(std::abs(pm.mean - expected) <= 4 * pm.stderr_ + 0.013 * expected);
}
