#include "renderer/rgb2spec_pbrt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "renderer/rgb2spec_fit.h"
#include "renderer/spectral_tables.h"

namespace sweep {
namespace {

constexpr int kSamples = 95;                  // the 5 nm CIE tables, 360..830 nm (pbrt's)
constexpr int kNodes = (kSamples - 1) * 3 + 1;  // 283: three Simpson-3/8 panels per 5 nm
constexpr double kLambda0 = 360, kLambda1 = 830;

// pbrt's sRGB matrices in rgb2spec_opt.cpp (6 digits; not the exact inverses of each other).
constexpr double kXyzToRgb[3][3] = {{3.240479, -1.537150, -0.498535},
                                    {-0.969256, 1.875991, 0.041556},
                                    {0.055648, -0.204043, 1.057311}};
constexpr double kRgbToXyz[3][3] = {{0.412453, 0.357580, 0.180423},
                                    {0.212671, 0.715160, 0.072169},
                                    {0.019334, 0.119193, 0.950227}};

struct Objective {
  double t[kNodes];           // (λ − 360) / 470
  double rgb_weight[3][kNodes];
  double white[3];            // XYZ of the illuminant, the CIELAB white
};

// Linear interpolation of a 5 nm table, clamped to its last interval (pbrt's cie_interp).
double interp5(const float* data, double lambda) {
  double x = (lambda - kLambda0) * (kSamples - 1) / (kLambda1 - kLambda0);
  int i = std::clamp(int(x), 0, kSamples - 2);
  double w = x - i;
  return (1 - w) * double(data[i]) + w * double(data[i + 1]);
}

const Objective& objective() {
  static const Objective o = [] {
    Objective o{};
    // pbrt's 5 nm CMFs: the 1 nm table's every fifth node (Sprague interpolation keeps the nodes).
    static_assert(kCieSamples == (kSamples - 1) * 5 + 1);
    float cmf5[3][kSamples];
    for (int i = 0; i < kSamples; ++i) {
      cmf5[0][i] = kCieX[5 * i];
      cmf5[1][i] = kCieY[5 * i];
      cmf5[2][i] = kCieZ[5 * i];
    }
    const double h = (kLambda1 - kLambda0) / (kNodes - 1);
    for (int i = 0; i < kNodes; ++i) {
      double lambda = kLambda0 + i * h;
      double xyz[3] = {interp5(cmf5[0], lambda), interp5(cmf5[1], lambda), interp5(cmf5[2], lambda)};
      // Sweep's D65 is tabulated as 1 at 560 nm; pbrt's is 100 there, divided by 10566.864...
      double illum = interp5(kCieD65, lambda) * 100.0 / 10566.864005283874576;
      double w = 3.0 / 8.0 * h;
      if (i == 0 || i == kNodes - 1) {
      } else if ((i - 1) % 3 == 2) {
        w *= 2;
      } else {
        w *= 3;
      }
      o.t[i] = (lambda - kLambda0) / (kLambda1 - kLambda0);
      for (int k = 0; k < 3; ++k) {
        o.rgb_weight[k][i] = 0;
        for (int j = 0; j < 3; ++j) o.rgb_weight[k][i] += kXyzToRgb[k][j] * xyz[j] * illum * w;
      }
      for (int j = 0; j < 3; ++j) o.white[j] += xyz[j] * illum * w;
    }
    return o;
  }();
  return o;
}

std::array<double, 3> lab_of_rgb(const double rgb[3]) {
  const Objective& o = objective();
  std::array<double, 3> xyz;
  for (int i = 0; i < 3; ++i) xyz[i] = kRgbToXyz[i][0] * rgb[0] + kRgbToXyz[i][1] * rgb[1] + kRgbToXyz[i][2] * rgb[2];
  return xyz_to_lab(xyz, {o.white[0], o.white[1], o.white[2]});
}

// CIELAB(target) − CIELAB(spectrum of c).
std::array<double, 3> residual(const std::array<double, 3>& c, const std::array<double, 3>& target_lab) {
  const Objective& o = objective();
  double out[3] = {0, 0, 0};
  for (int i = 0; i < kNodes; ++i) {
    double x = (c[0] * o.t[i] + c[1]) * o.t[i] + c[2];
    double s = 0.5 * x / std::sqrt(1.0 + x * x) + 0.5;
    for (int k = 0; k < 3; ++k) out[k] += o.rgb_weight[k][i] * s;
  }
  auto lab = lab_of_rgb(out);
  return {target_lab[0] - lab[0], target_lab[1] - lab[1], target_lab[2] - lab[2]};
}

using Column = std::array<std::array<float, 3>, kPbrtTableRes>;

Column fit_column(int l, int xi, int yi) {
  Column out{};
  const int start = kPbrtTableRes / 5;
  std::array<double, 3> c{0, 0, 0};
  for (int k = start; k < kPbrtTableRes; ++k) {
    pbrt_gauss_newton(pbrt_table_entry_rgb(l, xi, yi, k), c);
    out[k] = pbrt_lambda_coefficients(c);
  }
  c = {0, 0, 0};
  for (int k = start; k >= 0; --k) {
    pbrt_gauss_newton(pbrt_table_entry_rgb(l, xi, yi, k), c);
    out[k] = pbrt_lambda_coefficients(c);
  }
  return out;
}

// Columns fitted so far in this process, by (l, xi, yi): a scene's colours share cells, and the
// fit is a pure function of the indices, so the cache cannot change a value. At most 3·64² of them.
std::mutex column_mutex;
std::map<int, std::shared_ptr<const Column>> columns;

const Column& column(int l, int xi, int yi) {
  int key = (l * kPbrtTableRes + yi) * kPbrtTableRes + xi;
  {
    std::lock_guard<std::mutex> lock(column_mutex);
    auto it = columns.find(key);
    if (it != columns.end()) return *it->second;
  }
  auto col = std::make_shared<const Column>(fit_column(l, xi, yi));  // outside the lock
  std::lock_guard<std::mutex> lock(column_mutex);
  return *columns.emplace(key, std::move(col)).first->second;
}

}  // namespace

const char* rgb_upsampling_name(RgbUpsampling m) { return m == RgbUpsampling::PbrtTable ? "pbrt_table" : "exact"; }

float pbrt_table_z_node(int k) {
  auto smoothstep = [](double x) { return x * x * (3.0 - 2.0 * x); };
  return float(smoothstep(smoothstep(k / double(kPbrtTableRes - 1))));
}

std::array<double, 3> pbrt_table_entry_rgb(int l, int xi, int yi, int k) {
  double b = double(pbrt_table_z_node(k));
  double x = xi / double(kPbrtTableRes - 1), y = yi / double(kPbrtTableRes - 1);
  std::array<double, 3> rgb{};
  rgb[l] = b;
  rgb[(l + 1) % 3] = x * b;
  rgb[(l + 2) % 3] = y * b;
  return rgb;
}

double pbrt_gauss_newton(const std::array<double, 3>& rgb, std::array<double, 3>& c, int iterations) {
  const double rgb_in[3] = {rgb[0], rgb[1], rgb[2]};
  const std::array<double, 3> target = lab_of_rgb(rgb_in);
  const double eps = 1e-4;
  double r2 = 0;
  for (int it = 0; it < iterations; ++it) {
    std::array<double, 3> r = residual(c, target);
    double J[3][3];
    for (int i = 0; i < 3; ++i) {
      std::array<double, 3> lo = c, hi = c;
      lo[i] -= eps;
      hi[i] += eps;
      std::array<double, 3> r0 = residual(lo, target), r1 = residual(hi, target);
      for (int j = 0; j < 3; ++j) J[j][i] = (r1[j] - r0[j]) / (2 * eps);
    }
    double x[3], b[3] = {r[0], r[1], r[2]};
    if (!solve3_pivoted(J, b, x)) break;  // pbrt's generator would stop with an error here
    r2 = 0;
    for (int j = 0; j < 3; ++j) {
      c[j] -= x[j];
      r2 += r[j] * r[j];
    }
    double mx = std::max({c[0], c[1], c[2]});
    if (mx > 200)
      for (double& v : c) v *= 200 / mx;
    if (r2 < 1e-6) break;
  }
  return r2;
}

std::array<float, 3> pbrt_lambda_coefficients(const std::array<double, 3>& t) {
  const double c0 = 360.0, c1 = 1.0 / (830.0 - 360.0);
  const double A = t[0], B = t[1], C = t[2];
  return {float(A * c1 * c1), float(B * c1 - 2 * A * c0 * c1 * c1), float(C - B * c0 * c1 + A * (c0 * c1) * (c0 * c1))};
}

SigmoidPolynomial pbrt_polynomial_from_lambda(const std::array<float, 3>& l) {
  // a λ² + b λ + c with λ = 360 + 470 t.
  const double a = l[0], b = l[1], c = l[2];
  return {a * 470.0 * 470.0, 470.0 * (720.0 * a + b), 129600.0 * a + 360.0 * b + c};
}

std::array<float, 3> pbrt_table_entry(int l, int xi, int yi, int k) { return column(l, xi, yi)[k]; }

PbrtTableCell pbrt_table_cell(Vec3 rgb) {
  const int res = kPbrtTableRes;
  PbrtTableCell cell;
  cell.maxc = (rgb[0] > rgb[1]) ? ((rgb[0] > rgb[2]) ? 0 : 2) : ((rgb[1] > rgb[2]) ? 1 : 2);
  float z = rgb[cell.maxc];
  float x = rgb[(cell.maxc + 1) % 3] * float(res - 1) / z;
  float y = rgb[(cell.maxc + 2) % 3] * float(res - 1) / z;
  cell.xi = std::min(int(x), res - 2);
  cell.yi = std::min(int(y), res - 2);
  // FindInterval: the last node below z, within [0, res − 2].
  int below = 0;
  for (int i = 0; i < res; ++i)
    if (pbrt_table_z_node(i) < z) below = i + 1;
  cell.zi = std::clamp(below - 1, 0, res - 2);
  cell.dx = x - float(cell.xi);
  cell.dy = y - float(cell.yi);
  float z0 = pbrt_table_z_node(cell.zi), z1 = pbrt_table_z_node(cell.zi + 1);
  cell.dz = (z - z0) / (z1 - z0);
  return cell;
}

SigmoidPolynomial rgb_to_sigmoid_pbrt(Vec3 rgb) {
  for (int k = 0; k < 3; ++k) rgb[k] = std::clamp(rgb[k], 0.f, 1.f);
  if (rgb[0] == rgb[1] && rgb[1] == rgb[2]) {
    // Grey: pbrt's constant (0, 0, (v − 1/2) / sqrt(v (1 − v))), ±inf at 0 and 1.
    float v = rgb[0];
    const float inf = std::numeric_limits<float>::infinity();
    if (v <= 0) return {0, 0, -inf};
    if (v >= 1) return {0, 0, inf};
    return {0, 0, double((v - 0.5f) / std::sqrt(v * (1 - v)))};
  }
  PbrtTableCell c = pbrt_table_cell(rgb);
  std::array<float, 3> e[2][2][2];  // [dz][dy][dx]
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const Column& col = column(c.maxc, c.xi + a, c.yi + b);
      for (int dz = 0; dz < 2; ++dz) e[dz][b][a] = col[c.zi + dz];
    }
  // Trilinear in float, λ-space, as pbrt (the map to t-space is linear, so this is the same
  // spectrum up to float rounding).
  auto lerp_f = [](float t, float a, float b) { return (1 - t) * a + t * b; };
  std::array<float, 3> out;
  for (int i = 0; i < 3; ++i)
    out[i] = lerp_f(c.dz,
                    lerp_f(c.dy, lerp_f(c.dx, e[0][0][0][i], e[0][0][1][i]), lerp_f(c.dx, e[0][1][0][i], e[0][1][1][i])),
                    lerp_f(c.dy, lerp_f(c.dx, e[1][0][0][i], e[1][0][1][i]), lerp_f(c.dx, e[1][1][0][i], e[1][1][1][i])));
  return pbrt_polynomial_from_lambda(out);
}

SigmoidPolynomial rgb_to_sigmoid(Vec3 rgb, RgbUpsampling mode) {
  return mode == RgbUpsampling::PbrtTable ? rgb_to_sigmoid_pbrt(rgb) : rgb_to_sigmoid(rgb);
}

}  // namespace sweep
