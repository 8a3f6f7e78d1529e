// Sub-pixel registration by phase correlation. For moving(x) = reference(x - d), the normalised
// cross-power spectrum M conj(F) / |M conj(F)| is a pure phase ramp whose inverse DFT peaks at d.
// The integer peak is refined on the trigonometric interpolant of that correlation surface,
// evaluated directly as a DFT on ever finer grids around the peak (the upsampled-DFT idea of
// Guizar-Sicairos et al. 2008: 1/20 px over +-1 px, 1/400 px over +-1/20 px, then 1/4000 px
// over +-1/400 px), so the
// estimate is limited by the data, not by a peak-shape model. Nyquist bins (even sizes) are left
// out so that the interpolant is real and symmetric about its peak. Both images are apodised by a
// Tukey window (10 % raised-cosine edges, mean removed) first, since the frame edges do not move
// with the content and would otherwise bias the peak towards zero shift.
#pragma once
#include <vector>

#include "post/plane.h"

namespace sweep::post {

struct Shift {
  double dx = 0, dy = 0;
};

// d such that moving(x) ~ reference(x - d), from all channels together (their cross-power spectra
// are summed before normalising). All planes must have the same size.
Shift estimate_shift(const std::vector<Plane>& moving, const std::vector<Plane>& reference);

// p moved by s: out(x) = p(x - s), circularly, by a Fourier phase ramp (exact for band-limited
// periodic content; the Nyquist component is scaled by cos(pi s) so the result stays real).
Plane apply_shift(const Plane& p, Shift s);

}  // namespace sweep::post
