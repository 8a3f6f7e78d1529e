// Convolution of planes with a PSF, circular (the synthetic-blur model deconvolution inverts) or
// on a mirror-extended frame (a blur that does not wrap round the image edges).
#pragma once
#include "post/boundary.h"
#include "post/fft.h"
#include "post/plane.h"

namespace sweep::post {

// x circularly convolved with the PSF whose transfer function is `otf` (same size as x).
Plane convolve_periodic(const Plane& x, const Spectrum& otf);

// Boundary::Periodic: circular; Pad: mirror-extend by the PSF radius, convolve, crop (so the result
// near an edge is blurred with the mirror image rather than with the opposite edge).
// Taper is not a convolution boundary and is treated as Pad.
Plane convolve_plane(const Plane& x, const Plane& psf, Boundary boundary);

}  // namespace sweep::post
