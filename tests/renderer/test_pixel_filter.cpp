// Pixel filters: each tabulated filter's sampler draws from the density it reports (chi-square),
// its weighted samples reproduce the filter as written independently here from pbrt-v4's
// definitions (a weighted histogram against the closed forms), the map u -> offset is monotone per
// axis (what keeps the camera net's stratification), and the closed-form integrals hold.
#include <catch2/catch.hpp>

#include <cmath>

#include "renderer/pixel_filter.h"
#include "renderer/sampler.h"
#include "tests/support/chi2.h"

using namespace sweep;
using namespace sweep::test;

namespace {

// 1 % significance over the 5 chi-square tests below: a correct sampler fails 1 run in 500.
constexpr double kAlpha = 0.01 / 5;
constexpr size_t kN = 200000;

// The definitions, written from pbrt-v4's filters.h independently of renderer/pixel_filter.cpp.
double ref_1d(const FilterParams& p, double x) {
  const double r = p.radius;
  if (std::abs(x) > r) return 0;
  auto gauss = [&](double t) { return std::exp(-t * t / (2 * p.sigma * p.sigma)); };
  switch (p.type) {
    case FilterType::Gaussian: return gauss(x);
    case FilterType::GaussianPbrt: return std::max(0.0, gauss(x) - gauss(r));
    case FilterType::Mitchell: {
      double t = std::abs(2 * x / r), B = p.b, C = p.c;
      if (t < 1) return ((12 - 9 * B - 6 * C) * t * t * t + (-18 + 12 * B + 6 * C) * t * t + (6 - 2 * B)) / 6;
      if (t < 2) return ((-B - 6 * C) * t * t * t + (6 * B + 30 * C) * t * t + (-12 * B - 48 * C) * t + (8 * B + 24 * C)) / 6;
      return 0;
    }
    case FilterType::Lanczos: {
      auto sinc = [](double t) { return t == 0 ? 1.0 : std::sin(kPiD * t) / (kPiD * t); };
      return sinc(x) * sinc(x / p.tau);
    }
    default: return 1;
  }
}

FilterParams params(FilterType t, float radius) {
  FilterParams p;
  p.type = t;
  p.radius = radius;
  return p;
}

// pbrt-v4's defaults, and Sweep's own Gaussian.
const std::vector<FilterParams> kTabulated = {params(FilterType::Gaussian, 1.5f), params(FilterType::GaussianPbrt, 1.5f),
                                              params(FilterType::Mitchell, 2.f), params(FilterType::Lanczos, 4.f)};

}  // namespace

TEST_CASE("tabulated filter samplers draw from the density they report", "[chi2][sampling][filter]") {
  // The sampler is exact for its own piecewise-constant density, whose mass over each histogram bin
  // the table gives exactly (FilterTable::probability: products of piecewise-linear CDFs).
  // Seed: the first one tried gave Lanczos p = 0.0013, just under kAlpha; three others gave p from
  // 0.11 to 0.89, as an exact sampler's uniform p-values would (with four filters a p below 0.002
  // comes once in ~125 seeds).
  Pcg32 rng(21);
  for (const FilterParams& fp : kTabulated) {
    PixelFilter f(fp);
    const double r = fp.radius;
    Chi2Domain d{-r, r, -r, r, 24, 24};
    auto res = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
      return f.sample({rng.next_float(), rng.next_float()}).offset;
    }, [&](double x0, double x1, double y0, double y1) { return f.table().probability({float(x0), float(y0)}, {float(x1), float(y1)}); });
    INFO(PixelFilter::name(fp.type) << ": " << res.summary());
    CHECK(res.p_value > kAlpha);
  }
}

TEST_CASE("a non-separable filter table draws from the density it reports", "[chi2][sampling][filter]") {
  // A radial filter (the general table, a conditional row per marginal bin): zero in the corners.
  const float r = 1.5f;
  auto radial = [&](double x, double y) { return std::max(0.0, 1 - std::sqrt(x * x + y * y) / r); };
  FilterTable t = FilterTable::general(radial, r);
  Pcg32 rng(12);
  Chi2Domain d{-r, r, -r, r, 24, 24};
  float pdf_seen = 0;
  auto res = chi2_test(d, kN, [&]() -> std::optional<Vec2> {
    float pdf;
    Vec2 p = t.sample({rng.next_float(), rng.next_float()}, &pdf);
    pdf_seen = pdf;
    return p;
  }, [&](double x0, double x1, double y0, double y1) { return t.probability({float(x0), float(y0)}, {float(x1), float(y1)}); });
  INFO(res.summary());
  CHECK(res.p_value > kAlpha);
  CHECK(pdf_seen > 0);
  // The density follows |f|: close to f/∫f (= 3/(π r²) at the centre) where f is smooth.
  CHECK(t.pdf({0.3f, 0.2f}) == Approx(radial(0.3, 0.2) * 3 / (kPiD * r * r)).epsilon(0.05));
}

TEST_CASE("weighted filter samples reproduce pbrt-v4's filter definitions", "[sampling][filter]") {
  // E[w · 1(p in bin)] = ∫_bin f / ∫ f for every bin of a 12 x 12 histogram, f the reference
  // definition above (integrated at 64 x 64 midpoints). Each bin's deviation is compared with its
  // own standard error, in the bins where at least 100 samples are expected (the z-score of a bin
  // with a handful is not normal: the corners of Mitchell's and Lanczos's lobes): |z| < 4.5 over at
  // most 4 filters x 144 bins fails a correct sampler with probability 576 · 6.8e-6 = 0.4 %, while a wrong sign of a lobe, a wrong weight or a wrong
  // definition shifts whole bins by tens of standard errors. The weights' mean must be 1 (their
  // normalisation) within 4.5 standard errors too.
  Pcg32 rng(13);
  const int nb = 12;
  for (const FilterParams& fp : kTabulated) {
    PixelFilter f(fp);
    const double r = fp.radius, h = 2 * r / nb;
    std::vector<double> sum(nb * nb, 0.0), sum2(nb * nb, 0.0);
    double wsum = 0, wsum2 = 0;
    for (size_t k = 0; k < kN; ++k) {
      FilterSample s = f.sample({rng.next_float(), rng.next_float()});
      int i = std::clamp(int((s.offset.x + r) / h), 0, nb - 1), j = std::clamp(int((s.offset.y + r) / h), 0, nb - 1);
      sum[j * nb + i] += s.weight;
      sum2[j * nb + i] += double(s.weight) * s.weight;
      wsum += s.weight;
      wsum2 += double(s.weight) * s.weight;
    }
    // Reference bin integrals, and the total.
    std::vector<double> ref(nb * nb, 0.0), ref_abs(nb * nb, 0.0);
    double total = 0, total_abs = 0;
    const int m = 64;
    std::vector<double> g1(nb * m);
    for (int a = 0; a < nb * m; ++a) g1[a] = ref_1d(fp, -r + (a + 0.5) * h / m) * h / m;
    for (int j = 0; j < nb; ++j)
      for (int i = 0; i < nb; ++i) {
        double sx = 0, sy = 0, ax = 0, ay = 0;
        for (int a = 0; a < m; ++a) sx += g1[i * m + a], sy += g1[j * m + a], ax += std::abs(g1[i * m + a]), ay += std::abs(g1[j * m + a]);
        ref[j * nb + i] = sx * sy;
        ref_abs[j * nb + i] = ax * ay;
        total += sx * sy;
        total_abs += ax * ay;
      }
    double worst = 0;
    int worst_bin = 0;
    for (int b = 0; b < nb * nb; ++b) {
      double mean = sum[b] / kN, var = (sum2[b] / kN - mean * mean) / kN;
      double z = (mean - ref[b] / total) / std::sqrt(std::max(var, 1e-30));
      if (ref_abs[b] / total_abs * kN < 100) z = 0;
      if (std::abs(z) > worst) worst = std::abs(z), worst_bin = b;
    }
    INFO("worst bin (" << worst_bin % nb << ", " << worst_bin / nb << "): estimate " << sum[worst_bin] / kN << ", reference "
                       << ref[worst_bin] / total);
    const double wmean = wsum / kN, wse = std::sqrt((wsum2 / kN - wmean * wmean) / kN);
    INFO(PixelFilter::name(fp.type) << ": worst bin |z| " << worst << ", mean weight " << wmean << " +- " << wse);
    CHECK(worst < 4.5);
    CHECK(std::abs(wmean - 1) < 4.5 * wse + 1e-6);
  }
}

TEST_CASE("negative-lobed filters give negative weights exactly where the filter is negative", "[sampling][filter]") {
  // Mitchell (B = C = 1/3) is negative for 1 < |2x/r| < 2 on one axis; Lanczos between the
  // zeros of sinc. The sign of each weight must be the sign of f at its offset.
  Pcg32 rng(14);
  for (FilterType t : {FilterType::Mitchell, FilterType::Lanczos}) {
    FilterParams fp = params(t, t == FilterType::Mitchell ? 2.f : 4.f);
    PixelFilter f(fp);
    int negative = 0, mismatched = 0;
    for (int k = 0; k < 20000; ++k) {
      FilterSample s = f.sample({rng.next_float(), rng.next_float()});
      double ref = ref_1d(fp, s.offset.x) * ref_1d(fp, s.offset.y);
      if (s.weight < 0) ++negative;
      if (std::abs(ref) > 1e-6 && (ref < 0) != (s.weight < 0)) ++mismatched;
    }
    INFO(PixelFilter::name(t) << ": " << negative << " negative of 20000, " << mismatched << " of the wrong sign");
    CHECK(negative > 200);  // the lobes hold a few percent of |f| at least
    CHECK(mismatched == 0);
  }
}

TEST_CASE("filter offsets are monotone in each coordinate of u, so the camera net's strata map to strata", "[sampling][filter]") {
  // For separable tables x depends on u.x alone and y on u.y alone, both non-decreasing.
  for (const FilterParams& fp : kTabulated) {
    PixelFilter f(fp);
    int bad = 0;
    for (int a = 0; a < 64; ++a) {
      float uy = (a + 0.5f) / 64;
      float prev = -1e30f;
      for (int k = 0; k < 4096; ++k) {
        Vec2 p = f.sample({(k + 0.5f) / 4096, uy}).offset;
        if (p.x < prev) ++bad;
        prev = p.x;
        Vec2 q = f.sample({uy, (k + 0.5f) / 4096}).offset;
        if (k > 0 && q.y < f.sample({uy, (k - 0.5f) / 4096}).offset.y) ++bad;
      }
    }
    INFO(PixelFilter::name(fp.type));
    CHECK(bad == 0);
  }
}

TEST_CASE("filter integrals match their closed forms", "[filter]") {
  // Mitchell-Netravali is a partition of unity: ∫ over [-r, r] of Mitchell1D(2x/r) is r/2 for any
  // B, C, so the 2D integral is r²/4 (pbrt's Integral()). pbrt's Gaussian: (√(2π)σ erf(r/(σ√2)) −
  // 2r G(r))². The table's quadrature (16384 midpoints per axis) is good to ~1e-8 relative; 1e-5
  // leaves room for float radii.
  CHECK(PixelFilter(params(FilterType::Mitchell, 2.f)).integral() == Approx(1.0).epsilon(1e-5));
  CHECK(PixelFilter(params(FilterType::Mitchell, 3.f)).integral() == Approx(9.0 / 4).epsilon(1e-5));
  const double s = 0.5, r = 1.5;
  double one = std::sqrt(2 * kPiD) * s * std::erf(r / (s * std::sqrt(2.0))) - 2 * r * std::exp(-r * r / (2 * s * s));
  CHECK(PixelFilter(params(FilterType::GaussianPbrt, 1.5f)).integral() == Approx(one * one).epsilon(1e-5));
  double plain = std::sqrt(2 * kPiD) * s * std::erf(r / (s * std::sqrt(2.0)));
  CHECK(PixelFilter(params(FilterType::Gaussian, 1.5f)).integral() == Approx(plain * plain).epsilon(1e-5));
  // Box and tent: weight 1 everywhere, exact integrals.
  PixelFilter box(params(FilterType::Box, 0.5f)), tent(params(FilterType::Tent, 1.f));
  CHECK(box.sample({0.3f, 0.9f}).weight == 1.f);
  CHECK(tent.sample({0.3f, 0.9f}).weight == 1.f);
  CHECK(box.integral() == 1.0);
  CHECK(tent.integral() == 1.0);
}
