// Conductor: exact Fresnel against the normal-incidence formula for every bundled metal table,
// the complex Fresnel's k → 0 limit against the dielectric one, smooth mirror weights, the rough
// lobe's visible-normal sampling by chi-square, and its albedo by sampling against quadrature.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "renderer/scattering.h"
#include "tests/renderer/materials/bsdf_util.h"
#include "tests/support/chi2.h"

using namespace sweep;
using namespace sweep::test;

namespace {

constexpr double kAlpha = 0.01 / 6;  // 1 % overall over the chi-square runs in this file

// The table read independently of renderer/ior.cpp (the format the files' headers describe).
struct Table {
  std::vector<double> nm, n, k;
  std::pair<double, double> at(double l) const {
    if (l <= nm.front()) return {n.front(), k.front()};
    if (l >= nm.back()) return {n.back(), k.back()};
    size_t i = 1;
    while (nm[i] < l) ++i;
    double t = (l - nm[i - 1]) / (nm[i] - nm[i - 1]);
    return {n[i - 1] + t * (n[i] - n[i - 1]), k[i - 1] + t * (k[i] - k[i - 1])};
  }
};
Table read_table(const std::string& metal) {
  std::ifstream in(std::string(SWEEP_SOURCE_DIR) + "/scenes/data/ior/" + metal + ".txt");
  REQUIRE(in);
  Table t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double a, b, c;
    if (ss >> a >> b >> c) t.nm.push_back(a), t.n.push_back(b), t.k.push_back(c);
  }
  return t;
}

}  // namespace

TEST_CASE("conductor normal-incidence reflectance is ((n-1)^2+k^2)/((n+1)^2+k^2) for each metal", "[bsdf][conductor]") {
  double worst = 0;
  for (const char* metal : {"Au", "Ag", "Cu", "Al"}) {
    Table t = read_table(metal);
    REQUIRE(t.nm.size() >= 5);
    MaterialPtr m = material_from({{"type", "conductor"}, {"metal", metal}});
    REQUIRE(m->is_delta());
    for (float l = 360; l <= 830; l += 10) {
      SampledWavelengths w = wavelengths_at(l);
      auto [n, k] = t.at(w.lambda[0]);
      double expected = (sqr(n - 1) + k * k) / (sqr(n + 1) + k * k);
      // albedo() is the normal-incidence Fresnel; a normal-incidence mirror sample weighs the same.
      double got = m->albedo(TextureContext{}, w)[0];
      auto s = m->sample(TextureContext{}, {0, 0, 1}, 0.5f, {0.5f, 0.5f}, w);
      REQUIRE(s);
      worst = std::max(worst, std::abs(got - expected));
      INFO(metal << " at " << w.lambda[0] << " nm: " << got << " vs " << expected);
      // float complex arithmetic: ~1e-6; 1e-5 leaves margin.
      CHECK(got == Approx(expected).margin(1e-5));
      CHECK(s->f[0] * s->wi.z / s->pdf == Approx(expected).margin(1e-5));
    }
  }
  INFO("worst normal-incidence error " << worst);
  CHECK(worst < 1e-5);
  // Gold is yellow: it reflects red far more than blue.
  MaterialPtr au = material_from({{"type", "conductor"}, {"metal", "Au"}});
  // (The 1974 table's points at 620 and 826 nm are far apart, so R(650) ≈ 0.87 where denser
  // tables give ≈ 0.95: a known coarseness of this data, see scenes/data/ior/Au.txt.)
  CHECK(au->albedo({}, wavelengths_at(650))[0] - au->albedo({}, wavelengths_at(450))[0] > 0.4);
}

TEST_CASE("complex Fresnel with k = 0 equals the dielectric Fresnel at every angle", "[bsdf][conductor]") {
  for (float n : {1.2f, 1.5f, 2.4f})
    for (float c = 0.02f; c <= 1; c += 0.07f) CHECK(fresnel_conductor(c, n, 0) == Approx(fresnel_dielectric(c, n)).margin(2e-6));
  // Oblique incidence on a strong absorber reflects more at grazing angles (→ 1).
  CHECK(fresnel_conductor(0.01f, 0.2f, 3.f) > 0.9f);
}

TEST_CASE("rough conductor: VNDF sampling matches pdf() (chi-square) and agrees with eval()", "[chi2][bsdf][conductor]") {
  struct Case {
    json params;
    Vec3 wo;
  } cases[] = {
      {{{"roughness", 0.3}}, normalize(Vec3{0.f, 0.f, 1.f})},
      {{{"roughness", 0.3}}, normalize(Vec3{0.7f, 0.2f, 0.3f})},
      {{{"roughness", 0.6}}, normalize(Vec3{0.2f, -0.5f, -0.6f})},  // from below: two-sided
      {{{"alpha_x", 0.1}, {"alpha_y", 0.5}}, normalize(Vec3{0.4f, 0.4f, 0.6f})},
      {{{"alpha_x", 0.6}, {"alpha_y", 0.15}}, normalize(Vec3{-0.8f, 0.1f, 0.2f})},
      {{{"roughness", 0.08}}, normalize(Vec3{0.3f, 0.f, 0.9f})},
  };
  int which = 0;
  for (auto& c : cases) {
    json j = c.params;
    j["type"] = "conductor";
    j["metal"] = "Cu";
    MaterialPtr m = material_from(j);
    REQUIRE_FALSE(m->is_delta());
    Pcg32 rng(100 + which++);
    TextureContext tc{};
    auto w = wavelengths_at(550);
    Chi2Domain d{-1, 1, 0, 2 * kPi, 40, 80};
    int mismatches = 0;
    auto r = chi2_test(d, 400000, [&]() -> std::optional<Vec2> {
      auto s = m->sample(tc, c.wo, rng.next_float(), {rng.next_float(), rng.next_float()}, w);
      if (!s) return std::nullopt;
      if (std::abs(s->pdf - m->pdf(tc, c.wo, s->wi, w)) > 1e-3f * s->pdf) ++mismatches;
      if (std::abs(s->f[0] - m->eval(tc, c.wo, s->wi, w)[0]) > 1e-3f * s->f[0]) ++mismatches;
      return direction_to_chi2(s->wi);
    }, integrate_pdf([&](double ct, double phi) { return m->pdf(tc, c.wo, chi2_to_direction(ct, phi), w); }, 12));
    INFO(j.dump() << " wo.z " << c.wo.z << ": " << r.summary());
    CHECK(mismatches == 0);
    CHECK(r.p_value > kAlpha);
  }
}

TEST_CASE("rough conductor furnace: sampled albedo equals quadrature of eval and never exceeds 1", "[bsdf][conductor][furnace]") {
  // n = 1, k = 1000 reflects > 99.99 % at every angle: the lobe's albedo is then the microfacet
  // model's single-scattering energy, < 1 by the masking loss (more at high roughness, grazing).
  for (double a : {0.1, 0.4, 0.8}) {
    MaterialPtr m = material_from({{"type", "conductor"}, {"n", 1.0}, {"k", 1000.0}, {"roughness", a}});
    for (Vec3 wo : {Vec3{0, 0, 1}, normalize(Vec3{0.8f, 0.1f, 0.3f})}) {
      auto est = sampled_albedo(*m, wo, 200000);
      double quad = quadrature_albedo(*m, wo, 550, a < 0.2 ? 1600 : 400, a < 0.2 ? 200 : 400);
      INFO("alpha " << a << " wo.z " << wo.z << ": sampled " << est.mean << " ± " << est.stderr_ << ", quadrature " << quad);
      CHECK(est.mean <= 1 + 4 * est.stderr_);
      // 4 standard errors, plus 0.5 % for the midpoint rule on a peaked lobe.
      CHECK(std::abs(est.mean - quad) <= 4 * est.stderr_ + 0.005 * quad);
      // Single scattering loses the light reflected below the horizon or masked: little at
      // α = 0.1, most of it at α = 0.8 (0.43 head-on, which an independent quadrature agrees with).
      if (a == 0.1) CHECK(est.mean > 0.9);
    }
  }
}
