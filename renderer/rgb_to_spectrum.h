// Run-time side of the Jakob-Hanika upsampling: trilinear lookup of sigmoid-polynomial coefficients
// in the build-time table (renderer/rgb2spec_fit.h has the model and the fit).
#pragma once
#include <array>

#include "renderer/math.h"

namespace sweep {

struct SigmoidPolynomial {
  float c0 = 0, c1 = 0, c2 = 0;  // in normalised t = (λ − 360) / 470
  float operator()(float lambda) const {
    float t = (lambda - 360.f) * (1.f / 470.f);
    float x = (c0 * t + c1) * t + c2;
    // Clamped rather than tested for ±inf (the limits 0 and 1), so x² cannot overflow; the
    // four-wavelength SSE form in renderer/spectrum.cpp clamps the same way.
    x = x < -1e18f ? -1e18f : x;  // (written as selects so they compile to min/max)
    x = x > 1e18f ? 1e18f : x;
    return 0.5f + x / (2 * std::sqrt(1 + x * x));
  }
  float max_value() const;
};

// rgb components in [0, 1].
SigmoidPolynomial rgb_to_sigmoid(Vec3 rgb);

}  // namespace sweep
