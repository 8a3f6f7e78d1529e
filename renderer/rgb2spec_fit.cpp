#include "renderer/rgb2spec_fit.h"

#include <algorithm>
#include <cmath>

namespace sweep {

const double kXyzToSrgb[3][3] = {{3.2404542, -1.5371385, -0.4985314},
                                 {-0.9692660, 1.8760108, 0.0415560},
                                 {0.0556434, -0.2040259, 1.0572252}};
const double kSrgbToXyz[3][3] = {{0.4124564, 0.3575761, 0.1804375},
                                 {0.2126729, 0.7151522, 0.0721750},
                                 {0.0193339, 0.1191920, 0.9503041}};

static double sigmoid(double x) { return 0.5 + x / (2 * std::sqrt(1 + x * x)); }

static std::array<double, 3> mul(const double m[3][3], const std::array<double, 3>& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

// XYZ of a reflectance under the illuminant, normalised so the white reflector has Y = 1.
static std::array<double, 3> reflectance_xyz(const ColorMatching& cm, const Coeffs& c) {
  size_t n = cm.x.size();
  double X = 0, Y = 0, Z = 0, norm = 0;
  for (size_t i = 0; i < n; ++i) {
    double t = double(i) / double(n - 1);
    double s = sigmoid((c[0] * t + c[1]) * t + c[2]);
    double w = cm.illuminant[i] * ((i == 0 || i == n - 1) ? 0.5 : 1.0);  // trapezoid rule
    X += s * cm.x[i] * w;
    Y += s * cm.y[i] * w;
    Z += s * cm.z[i] * w;
    norm += cm.y[i] * w;
  }
  return {X / norm, Y / norm, Z / norm};
}

std::array<double, 3> reflectance_to_srgb(const ColorMatching& cm, const Coeffs& c) {
  return mul(kXyzToSrgb, reflectance_xyz(cm, c));
}

std::array<double, 3> xyz_to_lab(const std::array<double, 3>& xyz, const std::array<double, 3>& white) {
  auto f = [](double t) {
    const double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
  };
  double fx = f(xyz[0] / white[0]), fy = f(xyz[1] / white[1]), fz = f(xyz[2] / white[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

bool solve3_pivoted(double A[3][3], double b[3], double x[3]) {
  int p[3] = {0, 1, 2};
  for (int k = 0; k < 3; ++k) {
    int best = k;
    for (int i = k + 1; i < 3; ++i)
      if (std::abs(A[p[i]][k]) > std::abs(A[p[best]][k])) best = i;
    std::swap(p[k], p[best]);
    if (std::abs(A[p[k]][k]) < 1e-15) return false;
    for (int i = k + 1; i < 3; ++i) {
      double f = A[p[i]][k] / A[p[k]][k];
      for (int j = k; j < 3; ++j) A[p[i]][j] -= f * A[p[k]][j];
      b[p[i]] -= f * b[p[k]];
    }
  }
  for (int k = 2; k >= 0; --k) {
    double s = b[p[k]];
    for (int j = k + 1; j < 3; ++j) s -= A[p[k]][j] * x[j];
    x[k] = s / A[p[k]][k];
  }
  return true;
}

double fit_rgb(const ColorMatching& cm, const std::array<double, 3>& rgb, Coeffs& c) {
  const std::array<double, 3> white = reflectance_xyz(cm, {0, 0, 1e6});
  const std::array<double, 3> target = xyz_to_lab(mul(kSrgbToXyz, rgb), white);
  auto residual = [&](const Coeffs& cc) {
    auto lab = xyz_to_lab(reflectance_xyz(cm, cc), white);
    return std::array<double, 3>{lab[0] - target[0], lab[1] - target[1], lab[2] - target[2]};
  };
  double r_norm = 0;
  for (int iter = 0; iter < 60; ++iter) {
    auto r = residual(c);
    r_norm = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (r_norm < 1e-6) break;
    double J[3][3];
    for (int j = 0; j < 3; ++j) {
      Coeffs cp = c, cm2 = c;
      const double h = 1e-5;
      cp[j] += h;
      cm2[j] -= h;
      auto rp = residual(cp), rm = residual(cm2);
      for (int i = 0; i < 3; ++i) J[i][j] = (rp[i] - rm[i]) / (2 * h);
    }
    double b[3] = {-r[0], -r[1], -r[2]}, dx[3];
    if (!solve3_pivoted(J, b, dx)) break;
    // Damped step: the sigmoid saturates, and full steps from a poor start overshoot.
    double step = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
    double scale = step > 50 ? 50 / step : 1;
    for (int j = 0; j < 3; ++j) c[j] += dx[j] * scale;
    // Keep the quadratic's coefficients in a range where float evaluation stays accurate.
    double mx = std::max({std::abs(c[0]), std::abs(c[1]), std::abs(c[2])});
    if (mx > 400) for (auto& v : c) v *= 400 / mx;
  }
  return r_norm;
}

double rgb2spec_z_scale(int k, int res) {
  auto smoothstep = [](double x) { return x * x * (3 - 2 * x); };
  return smoothstep(smoothstep(double(k) / double(res - 1)));
}

std::array<double, 3> rgb2spec_cell_rgb(int l, int xi, int yi, int zi, int res) {
  double z = rgb2spec_z_scale(zi, res);
  double x = double(xi) / double(res - 1) * z, y = double(yi) / double(res - 1) * z;
  std::array<double, 3> rgb{};
  rgb[l] = z;
  rgb[(l + 1) % 3] = x;
  rgb[(l + 2) % 3] = y;
  return rgb;
}

void fit_rgb2spec_column(const ColorMatching& cm, int res, int l, int xi, int yi, float* data) {
  auto cell = [&](int zi) { return data + ((((size_t(l) * res + zi) * res + yi) * res + xi) * 3); };
  const int start = res / 5;
  Coeffs c{0, 0, 0};
  for (int zi = start; zi < res; ++zi) {
    fit_rgb(cm, rgb2spec_cell_rgb(l, xi, yi, zi, res), c);
    for (int k = 0; k < 3; ++k) cell(zi)[k] = float(c[k]);
  }
  c = {cell(start)[0], cell(start)[1], cell(start)[2]};
  for (int zi = start - 1; zi >= 0; --zi) {
    fit_rgb(cm, rgb2spec_cell_rgb(l, xi, yi, zi, res), c);
    for (int k = 0; k < 3; ++k) cell(zi)[k] = float(c[k]);
  }
}

}  // namespace sweep
