// Run-time side of the Jakob-Hanika upsampling: trilinear lookup of sigmoid-polynomial coefficients
// in the build-time table (renderer/rgb2spec_fit.h has the model and the fit), refined per value by
// Newton's method against the film's own integral (renderer/rgb2spec_refine.h).
#pragma once
#include <array>

#include "renderer/math.h"

namespace sweep {

struct SigmoidPolynomial {
  // In normalised t = (λ − 360) / 470. Double: a saturated colour's channel that is 1e-3 of the
  // others is a difference of terms ~1000 times larger, and float coefficients (c0·t² and c2 in
  // the hundreds) round it by up to 4e-4 of itself; the exact fit (rgb2spec_refine.h) needs 1e-4.
  double c0 = 0, c1 = 0, c2 = 0;
  float operator()(float lambda) const {
    // The quadratic in double too: c0·t² and c2 cancel where x is near 0.
    double t = (double(lambda) - 360.0) * (1.0 / 470.0);
    double xd = (c0 * t + c1) * t + c2;
    // Clamped rather than tested for ±inf (the limits 0 and 1), so x² cannot overflow; the
    // four-wavelength SSE form in renderer/spectrum.cpp clamps the same way.
    xd = xd < -1e18 ? -1e18 : xd;  // (written as selects so they compile to min/max)
    xd = xd > 1e18 ? 1e18 : xd;
    float x = float(xd);
    // S = 1/2 + x / (2 sqrt(1 + x²)) without its cancellation on the dark side: there S equals
    // g = 1 / (2 r (r + |x|)), r = sqrt(1 + x²), to float's relative precision (1/2 − 0.4997 would
    // leave S ≈ 3e-4 with 1e-4 relative error, and a channel made of such tails with as much).
    float r = std::sqrt(1 + x * x);
    float g = 0.5f / (r * (r + std::abs(x)));
    return x >= 0 ? 1 - g : g;
  }
  float max_value() const;
};

// rgb components in [0, 1]. The table alone: its round trip errs by up to a few percent in a small
// channel (0.6 % in blue for the light RGB (17, 12, 4) scaled to (0.5, 0.35, 0.12)).
SigmoidPolynomial rgb_to_sigmoid_table(Vec3 rgb);
// The table's coefficients refined so that the film renders the spectrum as `rgb` under D65 to
// ~1e-7 (fit_sigmoid_exact); ~10 µs a value. For many values use rgb_to_sigmoid_many.
SigmoidPolynomial rgb_to_sigmoid(Vec3 rgb);

}  // namespace sweep
