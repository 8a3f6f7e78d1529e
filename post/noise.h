// Synthetic sensor noise: optional Poisson shot noise (PHOTONS photons at value 1.0, so a pixel of
// value v becomes Poisson(v * PHOTONS) / PHOTONS), then additive white Gaussian noise of std sigma.
// Each sample draws from its own generator, seeded by hashing (seed, sample index): a
// counter-based stream, so the result is a function of (image, parameters, seed) only, never of
// how many threads ran or in which order.
#pragma once
#include <cstdint>
#include <optional>

#include "renderer/image_io.h"

namespace sweep::post {

struct NoiseParams {
  double gaussian_sigma = 0;
  std::optional<double> poisson_photons;
  uint64_t seed = 0;
};

// Adds noise to every channel of `img` in place and records the parameters in its metadata.
void add_noise(Image& img, const NoiseParams& params);

}  // namespace sweep::post
