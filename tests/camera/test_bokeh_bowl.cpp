// The ideal bowl bokeh: sampler against the exact radial CDF, density against Eq. (11).
#include <catch2/catch.hpp>

#include "tests/camera/bokeh_checks.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("bowl bokeh samples its density exactly", "[bokeh][chi2]") {
  auto b = make_bokeh_from_spec("bowl");
  auto polar = radial_polar_chi2(*b, 11);
  print_p("bowl polar", polar);
  INFO(polar.summary());
  CHECK(polar.p_value > kBokehAlpha);
  auto hist = radial_histogram_chi2(*b, 12);
  print_p("bowl radial", hist);
  INFO(hist.summary());
  CHECK(hist.p_value > kBokehAlpha);
}

TEST_CASE("bowl bokeh density is Eq. (11) normalised, CDF 1 - sqrt(1 - r^2)", "[bokeh]") {
  auto b = make_bokeh_from_spec("bowl");
  // Eq. (11) with A = 2 is 1/(2√(1 − r²)), of volume π; normalised it is 1/(2π√(1 − r²)). The point
  // is passed as floats: 6e-8 relative, amplified by 1/(1 − r²) <= 10 here, so 1e-6.
  for (double r : {0.0, 0.3, 0.7, 0.95})
    CHECK(b->density({float(r), 0.f}) == Approx(1 / (2 * kPiD * std::sqrt(1 - r * r))).epsilon(1e-6));
  CHECK(b->density({0.8f, 0.7f}) == 0);
  // Central difference of F against 2πrρ: the step 1e-6 leaves ~1e-6 relative error away from the rim.
  CHECK(density_vs_cdf_mismatch(*b) < 1e-4);
  CHECK(b->radial_cdf(0) == 0);
  CHECK(b->radial_cdf(1) == 1);
  // No light is lost: every weight is exactly 1.
  CHECK(mean_weight(*b, 13) == 1.0);
  CHECK(b->efficiency() == 1.0);
}
