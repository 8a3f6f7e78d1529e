// Exact RGB-to-spectrum fit at load time: the build-time table (renderer/rgb_to_spectrum.h) gives a
// starting point, and Newton's method on the three sigmoid-polynomial coefficients then solves
//   film_srgb(c) = rgb
// where film_srgb is the linear sRGB the film records, in expectation, for the spectrum S(c)·D65:
// the same CIE and D65 tables, linearly interpolated as the renderer evaluates them at continuous
// wavelengths, the same D65 normalisation (make_d65) and the same XYZ → sRGB matrix. The table alone
// is fitted in CIELAB on a 1 nm trapezoid rule and interpolated trilinearly; its round trip is off
// by up to a few percent in a small channel, and by 0.6 % in blue for the light RGB (17, 12, 4).
#pragma once
#include <array>
#include <vector>

#include "renderer/rgb_to_spectrum.h"

namespace sweep {

// The film's expected linear sRGB of the reflectance S(c) lit by make_d65(1), equivalently of the
// emitter S(c)·make_d65(1): ∫ S(c; λ) D65(λ) (x̄, ȳ, z̄)(λ) dλ / ∫ȳ, times the sRGB matrix, by
// Gauss-Legendre quadrature on 1 nm intervals (the CMF tables' kinks every 1 nm and D65's every
// 5 nm fall on interval ends).
// `jacobian`, if given, receives d rgb_i / d c_j.
std::array<double, 3> film_srgb_of_sigmoid(const std::array<double, 3>& c, double (*jacobian)[3] = nullptr);
// The same integral with S evaluated as the renderer does (SigmoidPolynomial::operator(), float
// at float wavelengths), on `intervals_per_nm` 3-point Gauss-Legendre intervals per nm: the
// independent check the tests use.
std::array<double, 3> film_srgb_of_polynomial(const SigmoidPolynomial& p, int intervals_per_nm = 4);

struct SigmoidFit {
  SigmoidPolynomial poly;
  double max_rel_error = 0;  // max over channels of |film_srgb − rgb| / rgb (inf for a channel at 0)
  int iterations = 0;
};
// rgb components in [0, 1] (clamped). Grey with v ≥ 1 or v ≤ 0 is the constant 1 or 0.
SigmoidFit fit_sigmoid_exact(Vec3 rgb);

// fit_sigmoid_exact(rgb).poly for many values (an image's texels): each distinct value is fitted
// once, in parallel; the result depends on the values only, not on the thread count.
std::vector<SigmoidPolynomial> rgb_to_sigmoid_many(const std::vector<Vec3>& rgb);

}  // namespace sweep
