// Image-quality metrics on [0,1] data.
//   PSNR = -10 log10(MSE): the peak value is 1, so no further scale appears.
//   SSIM as defined by Wang, Bovik, Sheikh and Simoncelli (2004): local statistics under an 11x11
//   Gaussian window of sigma 1.5 (normalised to unit sum), constants C1 = (K1 L)^2 and
//   C2 = (K2 L)^2 with K1 = 0.01, K2 = 0.03, L = 1, the SSIM map taken only where the window fits
//   inside the image (no padding) and averaged. Biased (1/N) local variances, as in the original.
#pragma once
#include "post/plane.h"

namespace sweep::post {

double mean_squared_error(const Plane& a, const Plane& b);
// +infinity for identical planes.
double psnr_from_mse(double mse);
// Needs planes of at least 11 x 11; throws std::invalid_argument otherwise.
double ssim(const Plane& a, const Plane& b);
// The local SSIM values whose mean ssim() is: (W - 10) x (H - 10), entry (x, y) for the window
// centred on pixel (x + 5, y + 5). A masked SSIM is the mean over the entries whose centre is in
// the mask.
Plane ssim_map(const Plane& a, const Plane& b);

// The central part of p with `border` pixels removed from every side.
Plane crop_border(const Plane& p, int border);

}  // namespace sweep::post
