// pbrt-v4's RGB-to-spectrum upsampling, for scenes imported from pbrt that should get pbrt's
// spectra (docs/pbrt-import.md, "Colour"): pbrt-v4 looks an RGB up in a 64³ table of
// sigmoid-polynomial coefficients (RGBToSpectrumTable::operator(), src/pbrt/util/color.cpp) and
// interpolates the cell's 8 entries trilinearly; the table is made at pbrt's build time by
// src/pbrt/cmd/rgb2spec_opt.cpp. Sweep keeps no such table: the entries a value needs are fitted
// when it is loaded, with pbrt's objective and in pbrt's order, so they are the ones pbrt's table
// holds (to float rounding), and then interpolated as pbrt does.
//
// pbrt's fit (re-implemented from its description in rgb2spec_opt.cpp, not Sweep's fit_rgb):
//  - the CIE 1931 CMFs and D65 at 5 nm (pbrt's rgb2spec_opt has the 5 nm table; Sweep's 1 nm CMF
//    table holds the same values at every fifth node, which is what is used), D65 divided by
//    10566.864005283874576, linearly interpolated onto 283 nodes 5/3 nm apart and integrated by
//    the composite Simpson 3/8 rule;
//  - the residual is CIELAB(target) − CIELAB(spectrum), both through pbrt's 6-digit sRGB matrices,
//    against the integrated white;
//  - undamped Gauss-Newton, central-difference Jacobian (step 1e-4), at most 15 iterations, the
//    coefficients scaled down when their largest (signed) value exceeds 200, stopping once the
//    squared residual before a step is below 1e-6;
//  - per (max channel, x, y) column of the table, z from index 12 (= 64/5) upward, each fit
//    starting from the previous one's result, and from 12 down to 0 starting again from zero;
//  - stored as float coefficients of λ in nm (c0·λ² + c1·λ + c2).
// What this reproduces: for saturated colours the interpolated spectra differ from a per-value fit
// (Sweep's default is the exact one, rgb2spec_refine.h) by up to ~0.6 % in the small channels of
// wall × light products (the Cornell room's walls, docs/pbrt-import.md), although both return
// nearly the same RGB under D65.
#pragma once
#include <array>
#include <string>

#include "renderer/rgb_to_spectrum.h"

namespace sweep {

enum class RgbUpsampling {
  Exact,      // fit_sigmoid_exact: the film renders the spectrum as the RGB to ~1e-7 (default)
  PbrtTable,  // pbrt-v4's 64³ table, trilinearly interpolated (rgb_to_sigmoid_pbrt)
};
// "exact" / "pbrt_table", the names scene files use.
const char* rgb_upsampling_name(RgbUpsampling m);

constexpr int kPbrtTableRes = 64;
// pbrt's z nodes: float(smoothstep(smoothstep(k / 63))).
float pbrt_table_z_node(int k);

// Where pbrt's lookup lands for an RGB in [0,1]³ (not grey): the max channel (pbrt breaks ties
// towards the later channel), the cell's lower corner and the offsets in it, in pbrt's float
// arithmetic.
struct PbrtTableCell {
  int maxc = 0, xi = 0, yi = 0, zi = 0;
  float dx = 0, dy = 0, dz = 0;
};
PbrtTableCell pbrt_table_cell(Vec3 rgb);

// The RGB a table entry stands for: rgb[l] = z node k, the next channels x·z and y·z.
std::array<double, 3> pbrt_table_entry_rgb(int l, int xi, int yi, int k);

// One Gauss-Newton fit with pbrt's objective, from `c` (t-space coefficients, t = (λ−360)/470),
// at most `iterations` steps; returns the squared CIELAB residual before the last step.
double pbrt_gauss_newton(const std::array<double, 3>& rgb, std::array<double, 3>& c, int iterations = 15);

// pbrt's float λ-space entry (c0 λ² + c1 λ + c2) of t-space coefficients, and back to t-space.
std::array<float, 3> pbrt_lambda_coefficients(const std::array<double, 3>& t_space);
SigmoidPolynomial pbrt_polynomial_from_lambda(const std::array<float, 3>& lambda_space);

// The table entry [l][k][yi][xi], as pbrt stores it (λ-space floats): its column is fitted once
// per process, in pbrt's order, and kept (a column is 64 fits, a few ms).
std::array<float, 3> pbrt_table_entry(int l, int xi, int yi, int k);

// RGBToSpectrumTable::operator() on pbrt's sRGB table: rgb clamped to [0,1].
SigmoidPolynomial rgb_to_sigmoid_pbrt(Vec3 rgb);

SigmoidPolynomial rgb_to_sigmoid(Vec3 rgb, RgbUpsampling mode);

}  // namespace sweep
