// Wiener deconvolution on a periodic plane: X = conj(H) Y / (|H|^2 + K(f)), with K(f) the
// noise-to-signal power ratio of the prior (post/image_prior.h):
//   constant prior   K = nsr, or, without an explicit nsr, sigma^2 / (var(y) - sigma^2) (noise
//                    variance over the signal variance left in the input);
//   power-law prior  K(f) = N sigma^2 / (c |f|^-gamma), which is 0 at f = 0 (the mean is kept).
#pragma once
#include <optional>

#include <nlohmann/json.hpp>

#include "post/fft.h"
#include "post/plane.h"

namespace sweep::post {

enum class PriorKind { Constant, PowerLaw };

struct WienerParams {
  PriorKind prior = PriorKind::Constant;
  std::optional<double> nsr;          // constant prior
  std::optional<double> noise_sigma;  // std of the white noise in [0,1] pixel units
  std::optional<double> gamma;        // power law: fixed exponent instead of the fitted one
};

// `otf` is the transfer function on y's grid. Fills `report` (if given) with the prior actually used.
Plane wiener_deconvolve_periodic(const Plane& y, const Spectrum& otf, const WienerParams& params,
                                 nlohmann::json* report = nullptr);

}  // namespace sweep::post
