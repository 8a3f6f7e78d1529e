// Smooth dielectric: Fresnel probabilities and directions of its two delta lobes, energy
// conservation, the Sellmeier glasses against their catalogue indices, the dispersion of a prism
// traced with the BSDF against Snell's law, and a glass sphere vanishing in a white furnace.
#include <catch2/catch.hpp>

#include "renderer/ior.h"
#include "renderer/scattering.h"
#include "tests/renderer/materials/bsdf_util.h"

using namespace sweep;
using namespace sweep::test;

namespace {

Vec3 dir_at(float theta_deg, float phi_deg = 30) {
  float t = theta_deg * kPi / 180, p = phi_deg * kPi / 180;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

}  // namespace

TEST_CASE("Fresnel for dielectrics: normal incidence, total internal reflection, reciprocity", "[bsdf][dielectric]") {
  for (float eta : {1.33f, 1.5f, 1.8f}) {
    // R(0) = ((η−1)/(η+1))², from either side.
    CHECK(fresnel_dielectric(1, eta) == Approx(sqr((eta - 1) / (eta + 1))).epsilon(1e-5));
    CHECK(fresnel_dielectric(-1, eta) == Approx(sqr((eta - 1) / (eta + 1))).epsilon(1e-5));
    // Beyond the critical angle from inside everything reflects.
    float crit = std::asin(1 / eta);
    CHECK(fresnel_dielectric(-std::cos(crit + 0.01f), eta) == 1.f);
    // Reciprocity: the same interface seen from the refracted direction reflects the same share.
    for (float th : {10.f, 40.f, 70.f, 85.f}) {
      float ci = std::cos(th * kPi / 180), st = std::sin(th * kPi / 180) / eta, ct = std::sqrt(1 - st * st);
      CHECK(fresnel_dielectric(ci, eta) == Approx(fresnel_dielectric(-ct, eta)).epsilon(1e-4));
    }
    // Brewster's angle: the parallel polarisation vanishes, so R = R_perp / 2 exactly there; the
    // unpolarised curve's value at tan θ_B = η is ((η² − 1)/(η² + 1))² / 2.
    float tb = std::atan(eta);
    CHECK(fresnel_dielectric(std::cos(tb), eta) == Approx(0.5f * sqr((eta * eta - 1) / (eta * eta + 1))).epsilon(1e-4));
  }
}

TEST_CASE("dielectric: reflect/refract directions and probabilities follow Fresnel and Snell", "[bsdf][dielectric]") {
  const float eta = 1.5f;
  MaterialPtr m = material_from({{"type", "dielectric"}, {"ior", eta}});
  REQUIRE(m->is_delta());
  Pcg32 rng(3);
  TextureContext tc{};
  for (float th : {0.f, 30.f, 60.f, 80.f}) {
    for (int side : {1, -1}) {
      Vec3 wo = dir_at(th);
      wo.z *= side;
      float R = fresnel_dielectric(wo.z, eta);
      const int n = 20000;
      int n_refl = 0;
      for (int i = 0; i < n; ++i) {
        auto w = wavelengths_at(550);
        auto s = m->sample(tc, wo, rng.next_float(), {0.5f, 0.5f}, w);
        REQUIRE(s);
        REQUIRE(s->delta);
        if (s->wi.z * wo.z > 0) {
          ++n_refl;
          CHECK(s->wi.x == Approx(-wo.x).margin(1e-6));
          CHECK(s->wi.y == Approx(-wo.y).margin(1e-6));
          CHECK(s->wi.z == Approx(wo.z).margin(1e-6));
          CHECK(s->pdf == Approx(R).epsilon(1e-5));
        } else {
          // Snell: η_o sin θo = η_i sin θi, the refracted ray in the plane of incidence, opposite azimuth.
          float etap = wo.z > 0 ? eta : 1 / eta;
          float so = std::sqrt(wo.x * wo.x + wo.y * wo.y), si = std::sqrt(s->wi.x * s->wi.x + s->wi.y * s->wi.y);
          CHECK(si * etap == Approx(so).margin(1e-5));
          if (so > 0) CHECK(s->wi.x * wo.y - s->wi.y * wo.x == Approx(0).margin(1e-5));
          CHECK(s->wi.x * wo.x + s->wi.y * wo.y <= 0);
          CHECK(s->pdf == Approx(1 - R).epsilon(1e-4));
          CHECK(s->eta == Approx(etap));
        }
      }
      // Binomial: the reflected share is within 4 standard deviations of R.
      double sd = std::sqrt(R * (1 - R) / n);
      INFO("theta " << th << " side " << side << ": reflected " << double(n_refl) / n << " vs R = " << R);
      CHECK(std::abs(double(n_refl) / n - R) <= 4 * sd + 1e-9);
    }
  }
}

TEST_CASE("dielectric furnace: R + T = 1, and the radiance weight is R + T/η²", "[bsdf][dielectric][furnace]") {
  const float eta = 1.5f;
  MaterialPtr m = material_from({{"type", "dielectric"}, {"ior", eta}});
  for (float th : {0.f, 45.f, 75.f}) {
    for (int side : {1, -1}) {
      Vec3 wo = dir_at(th);
      wo.z *= side;
      // Undoing the 1/η² of radiance transport, every sample weighs exactly R/R or T/T: the energy
      // balance R + T = 1 holds per sample, to float rounding.
      auto lossless = sampled_albedo(*m, wo, 20000, 550, [](const BsdfSample& s) { return double(s.eta) * s.eta; });
      INFO("theta " << th << " side " << side << ": mean " << lossless.mean);
      CHECK(lossless.mean == Approx(1).epsilon(1e-5));
      CHECK(lossless.delta_fraction == 1);
      // Radiance weight as sampled: R·1 + T·(1/η'²); stratified lobe choice leaves only the
      // stratum boundary as error (≈ 1/N).
      auto radiance = sampled_albedo(*m, wo, 20000);
      float R = fresnel_dielectric(wo.z, eta), etap = wo.z > 0 ? eta : 1 / eta;
      CHECK(radiance.mean == Approx(R + (1 - R) / (etap * etap)).margin(2e-4));
      CHECK(radiance.mean <= (wo.z > 0 ? 1.0 + 1e-6 : 1.0 / (etap * etap) + 1e-5));
    }
  }
}

TEST_CASE("Sellmeier glasses reproduce their catalogue indices and Abbe numbers", "[bsdf][dielectric][dispersion]") {
  // Schott catalogue: N-BK7 n_d = 1.51680, V_d = 64.17; N-SF11 n_d = 1.78472, V_d = 25.68;
  // fused silica (Malitson) n_d = 1.4585, V_d = 67.8. The catalogue rounds n_d to 5 decimals and
  // the Sellmeier fit is good to ~1e-5, so 1e-4 is a tight bound; V_d to ±0.3 (it divides by a
  // difference of two indices, n_F − n_C ≈ 0.008-0.03).
  struct Case {
    const char* name;
    double nd, vd;
  } cases[] = {{"BK7", 1.51680, 64.17}, {"N-SF11", 1.78472, 25.68}, {"fused_silica", 1.4585, 67.8}};
  for (auto& c : cases) {
    json j = {{"ior", c.name}};
    Params p(j, "", "m");
    DielectricIor ior = parse_dielectric_ior(p);
    REQUIRE(ior.dispersive);
    double nd = ior.eta->value(587.56f), nF = ior.eta->value(486.13f), nC = ior.eta->value(656.27f);
    INFO(c.name << ": n_d " << nd << " V_d " << (nd - 1) / (nF - nC));
    CHECK(nd == Approx(c.nd).margin(1e-4));
    CHECK((nd - 1) / (nF - nC) == Approx(c.vd).margin(0.3));
  }
  // Cauchy with B = 0 is constant, hence not dispersive.
  json cj = {{"cauchy", {{"A", 1.5}, {"B", 0.0}}}};
  Params cp(cj, "", "m");
  CHECK_FALSE(parse_dielectric_ior(cp).dispersive);
}

// A prism of apex angle A in the xz plane: the ray enters face 1 and leaves face 2. Each face's
// refraction is the BSDF's sample in that face's local frame (uc past R, so it refracts).
TEST_CASE("a dispersive prism bends each wavelength by Snell's law with the Sellmeier index", "[bsdf][dielectric][dispersion]") {
  MaterialPtr m = material_from({{"type", "dielectric"}, {"ior", "N-SF11"}});
  json j = {{"ior", "N-SF11"}};
  Params p(j, "", "m");
  SpectrumPtr n_of = parse_dielectric_ior(p).eta;
  const double A = 45 * kPiD / 180, theta1 = 50 * kPiD / 180;  // 60° would reflect N-SF11 totally
  // Face normals (outward) of a prism with its apex up: face 1 tilted by −A/2, face 2 by +A/2.
  const Vec3 n1{float(-std::cos(A / 2)), 0, float(std::sin(A / 2))}, n2{float(std::cos(A / 2)), 0, float(std::sin(A / 2))};
  // Incident direction of travel: θ1 from face 1's inward normal, tilted upwards relative to it.
  auto rotate_y = [](Vec3 v, double a) {
    return Vec3{float(v.x * std::cos(a) + v.z * std::sin(a)), v.y, float(-v.x * std::sin(a) + v.z * std::cos(a))};
  };
  const Vec3 d_in = rotate_y(-n1, -theta1);
  TextureContext tc{};
  auto refract_through = [&](Vec3 d, Vec3 n, SampledWavelengths& w) {
    Frame f(n);
    Vec3 wo = f.to_local(-d);
    // uc = 1⁻: past the Fresnel reflection probability, so the sample refracts.
    auto s = m->sample(tc, wo, kOneMinusEpsilon, {0.5f, 0.5f}, w);
    REQUIRE(s);
    REQUIRE(s->wi.z * wo.z < 0);
    return f.to_world(s->wi);
  };
  auto deviation_traced = [&](float lambda) {
    SampledWavelengths w = wavelengths_at(lambda);
    Vec3 inside = refract_through(d_in, n1, w);
    CHECK(w.secondary_terminated());  // dispersive refraction follows the hero alone
    CHECK(w.pdf[0] == Approx(1.0 / (kNumWavelengths * (kLambdaMax - kLambdaMin))));
    Vec3 out = refract_through(inside, n2, w);
    return std::acos(std::clamp(double(dot(out, d_in)), -1.0, 1.0));
  };
  auto deviation_snell = [&](float lambda) {
    double n = n_of->value(lambda);
    double t2 = std::asin(std::sin(theta1) / n), t3 = A - t2, t4 = std::asin(n * std::sin(t3));
    return theta1 + t4 - A;
  };
  double max_err = 0;
  for (float l : {400.f, 450.f, 500.f, 550.f, 600.f, 650.f, 700.f}) {
    double err = std::abs(deviation_traced(l) - deviation_snell(l));
    max_err = std::max(max_err, err);
    INFO(l << " nm: traced " << deviation_traced(l) * 180 / kPiD << " deg, Snell " << deviation_snell(l) * 180 / kPiD);
    // Float directions through two refractions: a few 1e-6 rad; 2e-5 rad (4 arcsec) bounds it.
    CHECK(err < 2e-5);
  }
  // The beam's spread between 400 and 700 nm is the predicted one (≈ 4.2° for N-SF11 at 45°, 50° incidence).
  double spread = deviation_traced(400) - deviation_traced(700), predicted = deviation_snell(400) - deviation_snell(700);
  INFO("spread " << spread * 180 / kPiD << " deg, predicted " << predicted * 180 / kPiD << ", max error " << max_err << " rad");
  CHECK(spread == Approx(predicted).margin(4e-5));
  CHECK(predicted > 0.02);
}

TEST_CASE("dispersive reflection keeps all wavelengths, weighted by R(λi)/R(λ0)", "[bsdf][dielectric][dispersion]") {
  MaterialPtr m = material_from({{"type", "dielectric"}, {"ior", "N-SF11"}});
  SampledWavelengths w = wavelengths_at(420);
  auto s = m->sample(TextureContext{}, dir_at(60), 0.f, {0.5f, 0.5f}, w);
  REQUIRE(s);
  REQUIRE(s->wi.z > 0);
  CHECK_FALSE(w.secondary_terminated());
  json j = {{"ior", "N-SF11"}};
  Params p(j, "", "m");
  SpectrumPtr n_of = parse_dielectric_ior(p).eta;
  for (int i = 0; i < kNumWavelengths; ++i)
    CHECK(s->f[i] * std::abs(s->wi.z) / s->pdf ==
          Approx(fresnel_dielectric(dir_at(60).z, n_of->value(w.lambda[i])) / fresnel_dielectric(dir_at(60).z, n_of->value(w.lambda[0]))).epsilon(1e-4));
}

TEST_CASE("white furnace: a glass sphere (dispersive or not) vanishes into the environment", "[furnace][dielectric]") {
  for (json ior : {json(1.5), json("N-SF11")}) {
    auto scene = scene_from(furnace_scene({{"type", "dielectric"}, {"ior", ior}}, 32));
    Image img = render_scene(*scene, 64);
    PixelMean pm = centre_mean(img);
    // Lossless interfaces and radiance scaling that cancels on the way in and out: every path
    // leaves with weight 1 (less what max_depth 32 truncates, < 1e-6 at R ≤ 0.1 per inner hit).
    // 4 standard errors of the pixel mean, plus 0.3 % for the D65 white point of the CIE tables
    // (as in test_furnace.cpp).
    INFO("ior " << ior << ": centre mean " << pm.mean << " ± " << pm.stderr_);
    CHECK(std::abs(pm.mean - 1) <= 4 * pm.stderr_ + 0.003);
  }
}
