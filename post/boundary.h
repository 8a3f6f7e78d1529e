// How a non-periodic image is made fit for FFT-based (circular) filtering. A real render's left and
// right edges do not match, and a circular filter sees that jump as an edge to deblur, which rings
// across the whole frame. Extending the frame by at least the PSF radius moves the wrap-around
// away from the image:
//   periodic  no extension: the right model for synthetic circular blur;
//   pad       mirror (half-sample symmetric) extension to 2W x 2H: that extension is itself periodic,
//             so there is no seam at all, and the frame edge is continuous (the classical
//             "reflective boundary"; 4x the FFT area);
//   taper     mirror margins cross-faded into their own circular blur, so that at the wrap-around
//             seam the data is exactly what the circular blur model predicts (an "edge taper").
#pragma once
#include <string>

#include "post/fft.h"
#include "post/plane.h"

namespace sweep::post {

enum class Boundary { Periodic, Pad, Taper };

// "periodic" | "pad" | "taper"; anything else is an InputError naming `flag`.
Boundary parse_boundary(const std::string& name, const std::string& flag);
const char* boundary_name(Boundary b);

// Where the original frame sits inside an extended plane.
struct Frame {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

// Extension for `boundary` (Pad or Taper) and a PSF of psf_w x psf_h: Pad doubles both sides;
// Taper adds at least the PSF radius on every side, rounded up to an FFT-friendly size.
Frame extended_frame(int width, int height, int psf_w, int psf_h, Boundary boundary, int* ext_w, int* ext_h);

// Mirror (half-sample symmetric) extension of p to ext_w x ext_h with p at `frame`.
Plane reflect_extend(const Plane& p, const Frame& frame, int ext_w, int ext_h);

// Cross-fades the margins of an extended plane into its circular blur by `otf` with a raised-cosine
// weight: 1 on the frame, 0 at the wrap-around seam.
Plane taper_margins(const Plane& extended, const Frame& frame, const Spectrum& otf);

Plane crop(const Plane& p, const Frame& frame);

}  // namespace sweep::post
