// The Jakob-Hanika (2019) RGB-to-spectrum fit: a reflectance is modelled as
//   s(t) = S(c0·t² + c1·t + c2),  S(x) = 1/2 + x / (2·sqrt(1 + x²)),  t = (λ − 360 nm) / 470 nm,
// and the three coefficients are found per RGB value by Gauss-Newton on the CIELAB difference
// between the target colour and the spectrum's colour under the colour space's illuminant.
// The build fits a whole table once (renderer/tools/spectral_tables_gen.cpp); the test suite refits
// a slice with the same code and compares.
#pragma once
#include <array>
#include <vector>

namespace sweep {

struct ColorMatching {
  // Samples at equal steps over 360..830 nm, the same number each (the build's: 471, 1 nm steps),
  // integrated by the trapezoid rule.
  std::vector<double> x, y, z, illuminant;
};

using Coeffs = std::array<double, 3>;

// Linear sRGB (D65) -> XYZ and back.
extern const double kXyzToSrgb[3][3];
extern const double kSrgbToXyz[3][3];

// The linear sRGB colour of reflectance `c` lit by the illuminant, normalised so that a perfect
// white reflector gives (1, 1, 1).
std::array<double, 3> reflectance_to_srgb(const ColorMatching& cm, const Coeffs& c);
// CIELAB of `xyz` against the white `white` (CIE 15: the cube root above (6/29)³, linear below).
std::array<double, 3> xyz_to_lab(const std::array<double, 3>& xyz, const std::array<double, 3>& white);
// A x = b by Gaussian elimination with partial pivoting (A and b are overwritten); false when a
// pivot is below 1e-15. The fits' 3 × 3 Gauss-Newton steps (this one and rgb2spec_pbrt.cpp's).
bool solve3_pivoted(double A[3][3], double b[3], double x[3]);
// Fits coefficients for `rgb` starting from `start`; returns the final CIELAB residual norm.
double fit_rgb(const ColorMatching& cm, const std::array<double, 3>& rgb, Coeffs& c);

// Table layout: [3 (max channel)][res (z)][res (y)][res (x)][3 coefficients], plus the z scale.
struct Rgb2SpecTable {
  int res = 0;
  std::vector<float> scale;
  std::vector<float> data;
};
double rgb2spec_z_scale(int k, int res);
// The RGB a table cell stands for.
std::array<double, 3> rgb2spec_cell_rgb(int l, int xi, int yi, int zi, int res);
// Fits one (l, x, y) column of the table, all z, starting near the middle of the z range and
// continuing outward so each fit starts from its neighbour's solution.
void fit_rgb2spec_column(const ColorMatching& cm, int res, int l, int xi, int yi, float* table_data);

}  // namespace sweep
