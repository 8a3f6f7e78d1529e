// A reusable chi-square goodness-of-fit test for sampling routines, in the style of Mitsuba's
// chi2 tests: draw N samples, histogram them over a 2D parameterisation of the domain, compare with
// the expected counts from the claimed density, pool bins whose expected count is below 5, and
// return the statistic and its p-value. A routine passes if p exceeds the significance level
// divided by the number of tests run (Šidák-style correction), so that a correct sampler fails
// rarely while a wrong density (a missing Jacobian, a wrong exponent) fails with near certainty.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "renderer/math.h"

namespace sweep::test {

struct Chi2Result {
  double statistic = 0;
  int dof = 0;
  double p_value = 0;
  int pooled_bins = 0;
  std::string summary() const;
};

// Regularised upper incomplete gamma Q(a, x): the chi-square survival function is Q(k/2, x/2).
double gamma_q(double a, double x);
double chi2_survival(double x, int dof);

struct Chi2Domain {
  // The histogram covers [x0,x1] × [y0,y1] in nx × ny bins.
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  int nx = 20, ny = 20;
};

// `sample` returns a point in the domain's coordinates (nullopt for a failed sample, which counts as
// a sample with no bin: it makes the test fail unless the expected mass says some is missing).
// `bin_probability(x0, x1, y0, y1)` returns the probability mass the density claims for a bin.
Chi2Result chi2_test(const Chi2Domain& d, size_t n_samples, const std::function<std::optional<Vec2>()>& sample,
                     const std::function<double(double, double, double, double)>& bin_probability);

// Convenience: a bin's probability by integrating `pdf` (density in the domain's coordinates) at
// k × k midpoints per bin. Fine for bounded densities; use an exact bin_probability for singular ones.
std::function<double(double, double, double, double)> integrate_pdf(std::function<double(double, double)> pdf, int k = 8);

// Directions as (cos θ, φ) ∈ [-1,1] × [0, 2π): the parameterisation Mitsuba uses; the density in
// those coordinates equals the solid-angle density.
Vec2 direction_to_chi2(Vec3 d);
Vec3 chi2_to_direction(double cos_theta, double phi);

}  // namespace sweep::test
