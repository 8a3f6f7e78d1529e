// The image prior of the Wiener filter: the expected power |X(f)|^2 of the sharp image per DFT bin.
//   constant   a fixed noise-to-signal ratio K for every frequency;
//   power law  E|X(f)|^2 = c |f|^-gamma (f in cycles/pixel), the classic natural-image spectrum
//              (gamma near 2), fitted to the input itself:
// The blurred input's expected power is |H(f)|^2 c |f|^-gamma + N sigma^2 (N pixels, white noise of
// std sigma). Radially averaging over log-spaced frequency bands, each band whose power stands
// clearly above the noise (more than 4 N sigma^2) and whose transfer function is not near a zero
// (mean |H|^2 > 1e-3) gives a sample of c |f|^-gamma = (mean|Y|^2 - N sigma^2) / mean|H|^2, and
// a least-squares line in log-log space gives log c and -gamma. gamma is clamped to [0.5, 4]; with
// fewer than three usable bands gamma falls back to 2 and c is fitted alone.
#pragma once
#include <optional>

#include "post/fft.h"

namespace sweep::post {

struct PowerLawSpectrum {
  double c = 1, gamma = 2;
  int bands_used = 0;
  double power(double f) const;  // c f^-gamma (infinite at f = 0)
};

// `noise_power` is N sigma^2, the expected |noise DFT|^2 per bin. A given `fixed_gamma` is kept
// and only c is fitted.
PowerLawSpectrum estimate_power_law(const Spectrum& blurred, const Spectrum& otf, double noise_power,
                                    std::optional<double> fixed_gamma);

}  // namespace sweep::post
