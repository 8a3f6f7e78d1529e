#include "post/metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <tbb/parallel_for.h>

namespace sweep::post {
namespace {

constexpr int kRadius = 5;  // 11 x 11 window
constexpr double kSigma = 1.5, kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;

std::vector<double> gaussian_window() {
  std::vector<double> w(2 * kRadius + 1);
  double sum = 0;
  for (int i = -kRadius; i <= kRadius; ++i) sum += w[i + kRadius] = std::exp(-0.5 * i * i / (kSigma * kSigma));
  for (double& v : w) v /= sum;
  return w;
}

// Separable "valid" filtering: out is (W - 10) x (H - 10); the 2-D window is the outer product of
// the 1-D one, which is the normalised 2-D Gaussian.
std::vector<double> filter_valid(const std::vector<double>& in, int W, int H, const std::vector<double>& w) {
  const int ow = W - 2 * kRadius, oh = H - 2 * kRadius;
  std::vector<double> rows(size_t(H) * ow), out(size_t(ow) * oh);
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int k = 0; k <= 2 * kRadius; ++k) s += w[k] * in[size_t(y) * W + x + k];
      rows[size_t(y) * ow + x] = s;
    }
  });
  tbb::parallel_for(0, oh, [&](int y) {
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int k = 0; k <= 2 * kRadius; ++k) s += w[k] * rows[size_t(y + k) * ow + x];
      out[size_t(y) * ow + x] = s;
    }
  });
  return out;
}

}  // namespace

double mean_squared_error(const Plane& a, const Plane& b) {
  if (a.width != b.width || a.height != b.height) throw std::invalid_argument("mean_squared_error: sizes differ");
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    double d = double(a.px[i]) - double(b.px[i]);
    sum += d * d;
  }
  return sum / double(a.size());
}

double psnr_from_mse(double mse) {
  return mse > 0 ? -10.0 * std::log10(mse) : std::numeric_limits<double>::infinity();
}

namespace {
// The local SSIM values in double precision, (W - 10) x (H - 10).
std::vector<double> local_ssim(const Plane& a, const Plane& b) {
  if (a.width != b.width || a.height != b.height) throw std::invalid_argument("ssim: sizes differ");
  const int W = a.width, H = a.height;
  if (W < 2 * kRadius + 1 || H < 2 * kRadius + 1) throw std::invalid_argument("ssim: image smaller than the 11x11 window");
  const size_t n = a.size();
  std::vector<double> x(n), y(n), xx(n), yy(n), xy(n);
  for (size_t i = 0; i < n; ++i) {
    x[i] = a.px[i], y[i] = b.px[i];
    xx[i] = x[i] * x[i], yy[i] = y[i] * y[i], xy[i] = x[i] * y[i];
  }
  auto w = gaussian_window();
  auto mx = filter_valid(x, W, H, w), my = filter_valid(y, W, H, w);
  auto sxx = filter_valid(xx, W, H, w), syy = filter_valid(yy, W, H, w), sxy = filter_valid(xy, W, H, w);
  std::vector<double> map(mx.size());
  for (size_t i = 0; i < mx.size(); ++i) {
    double vx = sxx[i] - mx[i] * mx[i], vy = syy[i] - my[i] * my[i], cxy = sxy[i] - mx[i] * my[i];
    map[i] = ((2 * mx[i] * my[i] + kC1) * (2 * cxy + kC2)) / ((mx[i] * mx[i] + my[i] * my[i] + kC1) * (vx + vy + kC2));
  }
  return map;
}
}  // namespace

Plane ssim_map(const Plane& a, const Plane& b) {
  std::vector<double> m = local_ssim(a, b);
  Plane map(a.width - 2 * kRadius, a.height - 2 * kRadius);
  for (size_t i = 0; i < m.size(); ++i) map.px[i] = float(m[i]);
  return map;
}

double ssim(const Plane& a, const Plane& b) {
  std::vector<double> m = local_ssim(a, b);
  double sum = 0;
  for (double v : m) sum += v;
  return sum / double(m.size());
}

Plane crop_border(const Plane& p, int border) {
  if (border <= 0) return p;
  const int w = p.width - 2 * border, h = p.height - 2 * border;
  if (w <= 0 || h <= 0) throw std::invalid_argument("crop_border: border leaves no pixels");
  Plane out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = p.at(x + border, y + border);
  return out;
}

}  // namespace sweep::post
