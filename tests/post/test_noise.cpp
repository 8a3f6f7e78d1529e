// Noise synthesis: statistics within sampling tolerance, determinism for a seed.
#include <catch2/catch.hpp>

#include <cmath>

#include <tbb/global_control.h>

#include "post/noise.h"
#include "renderer/image_io.h"

using namespace sweep;
using namespace sweep::post;

namespace {
void mean_std(const Image& img, double* mean, double* sd) {
  double s = 0, s2 = 0;
  for (float v : img.data) s += v, s2 += double(v) * v;
  const double n = double(img.data.size());
  *mean = s / n;
  *sd = std::sqrt(s2 / n - *mean * *mean);
}
}  // namespace

TEST_CASE("Gaussian noise has the requested mean and std", "[post][noise]") {
  Image img(256, 256, {"Y"});
  std::fill(img.data.begin(), img.data.end(), 0.5f);
  add_noise(img, NoiseParams{0.1, std::nullopt, 42});
  double mean, sd;
  mean_std(img, &mean, &sd);
  // N = 65536 samples: the mean's std error is 0.1/256 = 3.9e-4 and the std's relative std error
  // 1/sqrt(2N) = 0.28 %; 4 standard errors (false-failure odds ~1e-4, and the seed is fixed).
  CHECK(mean == Approx(0.5).margin(4 * 0.1 / 256));
  CHECK(sd == Approx(0.1).epsilon(4 / std::sqrt(2.0 * 65536)));
}

TEST_CASE("Poisson noise has mean v and variance v / photons", "[post][noise]") {
  Image img(256, 256, {"Y"});
  std::fill(img.data.begin(), img.data.end(), 0.5f);
  add_noise(img, NoiseParams{0.0, 100.0, 43});
  double mean, sd;
  mean_std(img, &mean, &sd);
  const double expected_sd = std::sqrt(0.5 / 100);  // lambda = 50 photons: var = 50 / 100^2
  CHECK(mean == Approx(0.5).margin(4 * expected_sd / 256));
  // Poisson's excess kurtosis 1/lambda barely widens the std's error; 4 standard errors again.
  CHECK(sd == Approx(expected_sd).epsilon(4 / std::sqrt(2.0 * 65536)));
  int fractional = 0;  // values are whole photon counts over 100
  for (float v : img.data) fractional += std::abs(v * 100 - std::round(v * 100)) > 1e-3;
  CHECK(fractional == 0);
}

TEST_CASE("noise is a function of the seed, not of the thread count", "[post][noise]") {
  Image base(97, 61, {"R", "G", "B"});
  for (size_t i = 0; i < base.data.size(); ++i) base.data[i] = float(i % 17) / 17.f;
  auto noisy = [&](uint64_t seed, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Image img = base;
    add_noise(img, NoiseParams{0.05, 200.0, seed});
    return img.data;
  };
  auto a = noisy(5, 1), b = noisy(5, 2), c = noisy(6, 2);
  CHECK(a == b);
  CHECK(a != c);
}
