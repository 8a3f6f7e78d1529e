#include "renderer/color.h"

#include <array>

#include "renderer/error.h"
#include "renderer/rgb2spec_fit.h"

namespace sweep {
namespace {

using M3 = std::array<std::array<double, 3>, 3>;

M3 mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

M3 inverse(const M3& m) {
  double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  M3 r;
  r[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
  r[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
  r[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
  r[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
  r[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
  r[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
  r[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
  r[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
  r[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
  return r;
}

std::array<double, 3> xy_to_XYZ(double x, double y) { return {x / y, 1.0, (1 - x - y) / y}; }

// RGB -> XYZ of a space from its primaries and white point (SMPTE RP 177).
M3 rgb_to_xyz_matrix(const std::array<float, 8>& c) {
  M3 P;
  for (int i = 0; i < 3; ++i) {
    auto v = xy_to_XYZ(c[2 * i], c[2 * i + 1]);
    for (int r = 0; r < 3; ++r) P[r][i] = v[r];
  }
  auto W = xy_to_XYZ(c[6], c[7]);
  M3 Pi = inverse(P);
  std::array<double, 3> S{};
  for (int i = 0; i < 3; ++i) S[i] = Pi[i][0] * W[0] + Pi[i][1] * W[1] + Pi[i][2] * W[2];
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 3; ++i) P[r][i] *= S[i];
  return P;
}

// Bradford chromatic adaptation from white `from` to white `to` (xy).
M3 bradford(double fx, double fy, double tx, double ty) {
  const M3 B = {{{0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367}, {0.0389, -0.0685, 1.0296}}};
  auto f = xy_to_XYZ(fx, fy), t = xy_to_XYZ(tx, ty);
  std::array<double, 3> lf{}, lt{};
  for (int i = 0; i < 3; ++i) {
    lf[i] = B[i][0] * f[0] + B[i][1] * f[1] + B[i][2] * f[2];
    lt[i] = B[i][0] * t[0] + B[i][1] * t[1] + B[i][2] * t[2];
  }
  M3 D{};
  for (int i = 0; i < 3; ++i) D[i][i] = lt[i] / lf[i];
  return mul(inverse(B), mul(D, B));
}

const std::array<float, 8> kSrgbChroma = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
const std::array<float, 8> kAp1Chroma = {0.713f, 0.293f, 0.165f, 0.830f, 0.128f, 0.044f, 0.32168f, 0.33767f};

const M3& xyz_d65_to_acescg() {
  static const M3 m = mul(inverse(rgb_to_xyz_matrix(kAp1Chroma)), bradford(0.3127, 0.3290, 0.32168, 0.33767));
  return m;
}

Vec3 apply(const double m[3][3], Vec3 v) {
  return {float(m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z), float(m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z),
          float(m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z)};
}

}  // namespace

ColorSpace parse_color_space(const std::string& name) {
  if (name == "srgb") return ColorSpace::LinearSrgb;
  if (name == "acescg") return ColorSpace::AcesCg;
  if (name == "xyz") return ColorSpace::Xyz;
  throw InputError("unknown colour space \"" + name + "\": expected srgb, acescg or xyz");
}

std::string color_space_name(ColorSpace cs) {
  switch (cs) {
    case ColorSpace::LinearSrgb: return "srgb";
    case ColorSpace::AcesCg: return "acescg";
    default: return "xyz";
  }
}

std::array<float, 8> color_space_chromaticities(ColorSpace cs) {
  if (cs == ColorSpace::AcesCg) return kAp1Chroma;
  if (cs == ColorSpace::Xyz) return {1, 0, 0, 1, 0, 0, 1.f / 3, 1.f / 3};
  return kSrgbChroma;
}

Vec3 xyz_to_rgb(ColorSpace cs, Vec3 xyz) {
  switch (cs) {
    case ColorSpace::LinearSrgb: return apply(kXyzToSrgb, xyz);
    case ColorSpace::AcesCg: {
      const M3& m = xyz_d65_to_acescg();
      double a[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a[i][j] = m[i][j];
      return apply(a, xyz);
    }
    default: return xyz;
  }
}

Vec3 srgb_to_xyz(Vec3 rgb) { return apply(kSrgbToXyz, rgb); }

}  // namespace sweep
