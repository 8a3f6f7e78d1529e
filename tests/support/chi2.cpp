#include "tests/support/chi2.h"

#include <cmath>
#include <cstdio>
#include <numeric>

namespace sweep::test {

std::string Chi2Result::summary() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "chi2 = %.2f, dof = %d, p = %.4g (%d low bins pooled)", statistic, dof, p_value, pooled_bins);
  return buf;
}

// Series for P(a, x) when x < a + 1, continued fraction (modified Lentz) for Q otherwise.
double gamma_q(double a, double x) {
  if (x <= 0) return 1;
  double gln = std::lgamma(a);
  if (x < a + 1) {
    double ap = a, sum = 1 / a, del = sum;
    for (int n = 0; n < 10000; ++n) {
      ap += 1;
      del *= x / ap;
      sum += del;
      if (std::abs(del) < std::abs(sum) * 1e-15) break;
    }
    return 1 - sum * std::exp(-x + a * std::log(x) - gln);
  }
  double b = x + 1 - a, c = 1 / 1e-300, d = 1 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::abs(c) < 1e-300) c = 1e-300;
    d = 1 / d;
    double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - gln) * h;
}

double chi2_survival(double x, int dof) { return gamma_q(0.5 * dof, 0.5 * x); }

Chi2Result chi2_test(const Chi2Domain& d, size_t n, const std::function<std::optional<Vec2>()>& sample,
                     const std::function<double(double, double, double, double)>& bin_probability) {
  std::vector<double> observed(size_t(d.nx) * d.ny, 0.0), expected(size_t(d.nx) * d.ny, 0.0);
  double outside_obs = 0;
  for (size_t i = 0; i < n; ++i) {
    auto p = sample();
    if (!p) {
      outside_obs += 1;
      continue;
    }
    int bx = int(std::floor((p->x - d.x0) / (d.x1 - d.x0) * d.nx));
    int by = int(std::floor((p->y - d.y0) / (d.y1 - d.y0) * d.ny));
    if (bx == d.nx && p->x <= d.x1) bx = d.nx - 1;
    if (by == d.ny && p->y <= d.y1) by = d.ny - 1;
    if (bx < 0 || by < 0 || bx >= d.nx || by >= d.ny) {
      outside_obs += 1;
      continue;
    }
    observed[size_t(by) * d.nx + bx] += 1;
  }
  double total_p = 0;
  for (int by = 0; by < d.ny; ++by)
    for (int bx = 0; bx < d.nx; ++bx) {
      double xa = d.x0 + (d.x1 - d.x0) * bx / d.nx, xb = d.x0 + (d.x1 - d.x0) * (bx + 1) / d.nx;
      double ya = d.y0 + (d.y1 - d.y0) * by / d.ny, yb = d.y0 + (d.y1 - d.y0) * (by + 1) / d.ny;
      double pr = bin_probability(xa, xb, ya, yb);
      expected[size_t(by) * d.nx + bx] = pr * double(n);
      total_p += pr;
    }
  // The mass the density puts outside the domain is one more bin.
  observed.push_back(outside_obs);
  expected.push_back(std::max(0.0, 1 - total_p) * double(n));

  // Pool bins with expected count < 5 into one (Mitsuba does the same), sorted by expectation.
  std::vector<size_t> order(observed.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
  Chi2Result r;
  double pool_obs = 0, pool_exp = 0;
  int bins = 0;
  for (size_t k : order) {
    // Bins the density claims nothing for join the pool of low bins: a numerically integrated
    // density misses slivers at its support's edge, while a sampler that really puts mass where
    // the density has none still fails, through the pooled bin's large (O − E)² / E.
    if (expected[k] < 5) {
      pool_obs += observed[k];
      pool_exp += expected[k];
      r.pooled_bins++;
      continue;
    }
    r.statistic += sqr(observed[k] - expected[k]) / expected[k];
    bins++;
  }
  if (pool_exp > 0) {
    r.statistic += sqr(pool_obs - pool_exp) / pool_exp;
    bins++;
  }
  r.dof = std::max(1, bins - 1);
  r.p_value = chi2_survival(r.statistic, r.dof);
  return r;
}

std::function<double(double, double, double, double)> integrate_pdf(std::function<double(double, double)> pdf, int k) {
  return [pdf = std::move(pdf), k](double x0, double x1, double y0, double y1) {
    double sum = 0;
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i) sum += pdf(x0 + (x1 - x0) * (i + 0.5) / k, y0 + (y1 - y0) * (j + 0.5) / k);
    return sum * (x1 - x0) * (y1 - y0) / (k * k);
  };
}

Vec2 direction_to_chi2(Vec3 d) {
  float phi = std::atan2(d.y, d.x);
  if (phi < 0) phi += 2 * kPi;
  return {std::clamp(d.z, -1.f, 1.f), phi};
}

Vec3 chi2_to_direction(double cos_theta, double phi) {
  double s = std::sqrt(std::max(0.0, 1 - cos_theta * cos_theta));
  return {float(s * std::cos(phi)), float(s * std::sin(phi)), float(cos_theta)};
}

}  // namespace sweep::test
