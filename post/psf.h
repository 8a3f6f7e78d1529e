// Point-spread functions as the project stores them: single-channel float EXR (channel "Y"),
// unit sum, origin at pixel (width/2, height/2) in integer division (the ifftshift convention).
#pragma once
#include <string>

#include "post/fft.h"
#include "post/plane.h"

namespace sweep::post {

// Reads the "Y" channel (or the only channel) of a PSF image. Throws InputError naming the file if
// the file is unreadable, has no single luminance channel, holds non-finite values or sums to <= 0.
// The values are used as stored (not renormalised), so a filter built from them is exactly the
// formula written with this PSF.
Plane read_psf(const std::string& path);

// The PSF laid into a width x height plane with its origin pixel at (0, 0), wrapping around the
// edges (values that land on the same pixel add, as circular convolution with a larger kernel does).
Plane embed_psf_at_origin(const Plane& psf, int width, int height);

// Optical transfer function on a width x height grid: the DFT of the embedded PSF.
Spectrum optical_transfer_function(const Plane& psf, int width, int height);

}  // namespace sweep::post
