// Sprague interpolation (renderer/sprague.h), which takes the 5 nm CIE 1931 colour-matching
// functions to the 1 nm table the renderer uses: its algebraic properties, its accuracy on a smooth
// curve, and the build's 1 nm table against it.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "renderer/spectral_tables.h"
#include "renderer/sprague.h"

using namespace sweep;

TEST_CASE("Sprague interpolation keeps the nodes and reproduces low-degree polynomials", "[color][sprague]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 20, k = 5;
  std::vector<double> y(n);
  for (double& v : y) v = u(rng);
  auto f = sprague_interpolate(y, k);
  REQUIRE(f.size() == size_t((n - 1) * k + 1));
  // The nodes come back bit for bit (the 5 nm values are the CIE's own at those wavelengths).
  for (int i = 0; i < n; ++i) CHECK(f[i * k] == y[i]);

  // A straight line everywhere, the two extrapolated nodes at each end included (the CIE's end
  // coefficients are exact for lines only).
  for (int i = 0; i < n; ++i) y[i] = 0.3 - 0.7 * i;
  f = sprague_interpolate(y, k);
  for (size_t j = 0; j < f.size(); ++j) CHECK(f[j] == Approx(0.3 - 0.7 * double(j) / k).margin(1e-12));

  // Degree ≤ 4 in the interior (intervals whose six nodes are all real): the five-point difference
  // formulas for the first two derivatives are exact there, and the quintic with those end
  // derivatives is the polynomial itself. Relative to the polynomial's range (≈ 3e4 here).
  for (int deg = 0; deg <= 4; ++deg) {
    std::vector<double> c(deg + 1);
    for (double& v : c) v = u(rng);
    auto p = [&](double x) {
      double s = 0;
      for (int m = deg; m >= 0; --m) s = s * x + c[m];
      return s;
    };
    double range = 0;
    for (int i = 0; i < n; ++i) range = std::max(range, std::abs(y[i] = p(i)));
    f = sprague_interpolate(y, k);
    for (int j = 2 * k; j <= (n - 3) * k; ++j) {
      INFO("degree " << deg << " at x = " << double(j) / k);
      CHECK(std::abs(f[j] - p(double(j) / k)) <= 1e-13 * std::max(1.0, range));
    }
  }
  CHECK_THROWS(sprague_interpolate({1, 2, 3, 4, 5}, 5));
}

TEST_CASE("Sprague interpolation of a smooth 5 nm curve to 1 nm errs far less than linear", "[color][sprague]") {
  // Two Gaussians of σ = 20 nm (narrower than x̄'s blue lobe, σ ≈ 17-24 nm on its two sides, at the
  // low end), sampled at 360..830 nm every 5 nm: Sprague's 1 nm values err by 2.6e-5, linear
  // interpolation's by 7.3e-3.
  auto g = [](double l) { return std::exp(-0.5 * std::pow((l - 560) / 20, 2)) + 0.5 * std::exp(-0.5 * std::pow((l - 440) / 20, 2)); };
  std::vector<double> y;
  for (int i = 0; i < 95; ++i) y.push_back(g(360 + 5 * i));
  auto f = sprague_interpolate(y, 5);
  double worst = 0, worst_linear = 0;
  for (int j = 0; j < 471; ++j) {
    double l = 360 + j, a = (j % 5) / 5.0;
    worst = std::max(worst, std::abs(f[j] - g(l)));
    double lin = j % 5 ? (1 - a) * y[j / 5] + a * y[j / 5 + 1] : y[j / 5];
    worst_linear = std::max(worst_linear, std::abs(lin - g(l)));
  }
  CHECK(worst < 5e-5);
  CHECK(worst_linear > 100 * worst);
}

TEST_CASE("the build's 1 nm CIE 1931 table is the Sprague interpolation of its 5 nm nodes", "[color][sprague]") {
  const float* tables[3] = {kCieX, kCieY, kCieZ};
  for (int c = 0; c < 3; ++c) {
    std::vector<double> nodes;
    for (int i = 0; i < 95; ++i) nodes.push_back(tables[c][5 * i]);
    auto f = sprague_interpolate(nodes, 5);
    REQUIRE(f.size() == size_t(kCieSamples));
    for (int j = 0; j < kCieSamples; ++j) {
      INFO("function " << c << " at " << 360 + j << " nm");
      // The table is float; the generator interpolates the double values read from colord-data,
      // and clamps z̄'s ringing (−8.5e-7 at 651-654 nm) to 0.
      CHECK(double(tables[c][j]) == Approx(std::max(f[j], 0.0)).epsilon(1e-6).margin(1e-9));
    }
  }
  // ȳ's 1 nm sum against the 5 nm trapezoid integral of the same function: ȳ is flat at both ends
  // of 360-830 nm, so both quadratures are accurate far beyond the 1e-6 required here (measured:
  // 106.857032 and 106.857028).
  double s1 = 0, s5 = 0;
  for (int j = 0; j < kCieSamples; ++j) s1 += kCieY[j];
  for (int i = 0; i < 95; ++i) s5 += kCieY[5 * i] * ((i == 0 || i == 94) ? 2.5 : 5.0);
  CHECK(s1 == Approx(s5).epsilon(1e-6));
}
