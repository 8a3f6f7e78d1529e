// PSNR and SSIM against cases computable by hand.
#include <catch2/catch.hpp>

#include <cmath>

#include "post/metrics.h"
#include "post_test_support.h"

using namespace sweep::post;

TEST_CASE("PSNR of a constant offset is -10 log10(offset^2)", "[post][metrics]") {
  Plane a = test::natural_like_image(40, 30, 9), b = a;
  for (float& v : b.px) v += 0.1f;
  // Each difference is 0.1 up to float rounding of values near 1 (6e-8), so the MSE is 0.01 to
  // about 1e-6 relative and the PSNR 20 dB to ~5e-6 dB.
  CHECK(mean_squared_error(a, b) == Approx(0.01).epsilon(2e-6));
  CHECK(psnr_from_mse(mean_squared_error(a, b)) == Approx(20.0).margin(1e-4));
  CHECK(std::isinf(psnr_from_mse(mean_squared_error(a, a))));
}

TEST_CASE("SSIM: identical images 1, an image and its negative below 0, constants by formula", "[post][metrics]") {
  Plane a = test::natural_like_image(48, 48, 10);
  // Numerator and denominator are then the same floating-point expression.
  CHECK(ssim(a, a) == Approx(1.0).margin(1e-12));
  Plane neg = a;
  for (float& v : neg.px) v = 1.f - v;
  CHECK(ssim(a, neg) < 0);
  // Constant images: no variance, so SSIM = (2ab + C1) / (a^2 + b^2 + C1), C1 = 1e-4.
  Plane c1(20, 20, 0.25f), c2(20, 20, 0.5f);
  double expected = (2 * 0.25 * 0.5 + 1e-4) / (0.25 * 0.25 + 0.5 * 0.5 + 1e-4);
  CHECK(ssim(c1, c2) == Approx(expected).epsilon(1e-9));
}

TEST_CASE("SSIM agrees with scikit-image's Gaussian-window SSIM", "[post][metrics]") {
  // An independent implementation: skimage's structural_similarity with the Wang et al. settings
  // (gaussian_weights, sigma 1.5, biased covariance, data_range 1). Skipped without skimage.
  if (std::system("/usr/bin/python3 -c 'import skimage.metrics' 2>/dev/null") != 0) {
    WARN("python3-skimage not available: skipping the cross-check");
    return;
  }
  test::TempDir t;
  Plane a = test::natural_like_image(64, 48, 11), b = test::natural_like_image(64, 48, 12);
  for (size_t i = 0; i < b.size(); ++i) b.px[i] = 0.7f * a.px[i] + 0.3f * b.px[i];
  auto dump = [&](const Plane& p, const std::string& name) {
    FILE* f = std::fopen(t.file(name).c_str(), "wb");
    std::fwrite(p.px.data(), sizeof(float), p.size(), f);
    std::fclose(f);
  };
  dump(a, "a.raw");
  dump(b, "b.raw");
  std::string py = "import numpy as np; from skimage.metrics import structural_similarity as s; "
                   "a=np.fromfile('" + t.file("a.raw") + "',np.float32).reshape(48,64).astype(float); "
                   "b=np.fromfile('" + t.file("b.raw") + "',np.float32).reshape(48,64).astype(float); "
                   "print(repr(s(a,b,gaussian_weights=True,sigma=1.5,use_sample_covariance=False,data_range=1.0)))";
  std::string cmd = "/usr/bin/python3 -c \"" + py + "\" > '" + t.file("out.txt") + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  FILE* f = std::fopen(t.file("out.txt").c_str(), "r");
  double theirs = 0;
  REQUIRE(std::fscanf(f, "%lf", &theirs) == 1);
  std::fclose(f);
  // Same window (11x11, truncated at 3.5 sigma), same valid region: only summation order differs.
  CHECK(ssim(a, b) == Approx(theirs).epsilon(1e-6));
}
