// Richardson-Lucy deconvolution on a periodic plane: the maximum-likelihood estimate under Poisson
// noise, x <- x * (psf^T (*) (y / (psf (*) x))), started from the (non-negative) input. Negative
// input values are clamped to 0 first, since the method assumes non-negative photon counts.
#pragma once
#include "post/fft.h"
#include "post/plane.h"

namespace sweep::post {

Plane richardson_lucy_periodic(const Plane& y, const Spectrum& otf, int iterations);

}  // namespace sweep::post
