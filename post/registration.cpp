#include "post/registration.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "post/fft.h"
#include "post/spectral_ops.h"

namespace sweep::post {
namespace {

using CD = std::complex<double>;
constexpr double kTwoPi = 2 * std::numbers::pi;
// Measured on 384^2 windows of skimage's astronaut with noise 0.01 and shifts up to 11 px: without
// apodisation the error reached 0.08 px at half-pixel shifts; with 10 % Tukey edges it stays below
// 0.003 px (25 % and 50 % edges did no better). The price: on an exactly circular shift, which
// unwindowed phase correlation recovers exactly, the window (which does not move) biases the
// estimate by ~0.002 px. Real frames are not periodic, so the window is always applied.
constexpr double kTukeyFraction = 0.1;

// The correlation surface r(x, y) = Re sum over all bins of R e^{+2 pi i (kx x / W + fy y / H)},
// summed from the half spectrum (weight 2 for the columns that stand for a conjugate pair).
// Evaluated on the grid xs x ys; returns the best point.
Shift refine_on_grid(const Spectrum& r, const std::vector<double>& xs, const std::vector<double>& ys) {
  const int W = r.width, H = r.height, cols = r.cols(), nx = int(xs.size()), ny = int(ys.size());
  std::vector<CD> ex(size_t(cols) * nx), ey(size_t(H) * ny);
  for (int kx = 0; kx < cols; ++kx) {
    double weight = kx == 0 ? 1.0 : 2.0;
    for (int i = 0; i < nx; ++i) ex[size_t(kx) * nx + i] = weight * std::polar(1.0, kTwoPi * kx * xs[i] / W);
  }
  for (int ky = 0; ky < H; ++ky) {
    int fy = signed_row_frequency(ky, H);
    for (int j = 0; j < ny; ++j) ey[size_t(ky) * ny + j] = std::polar(1.0, kTwoPi * fy * ys[j] / H);
  }
  // a[ky][i] = sum_kx R(kx, ky) ex[kx][i]: rows are independent, so split them over threads.
  std::vector<CD> a(size_t(H) * nx);
  tbb::parallel_for(0, H, [&](int ky) {
    for (int kx = 0; kx < cols; ++kx) {
      CD v(r.at(kx, ky));
      if (v == CD(0)) continue;
      for (int i = 0; i < nx; ++i) a[size_t(ky) * nx + i] += v * ex[size_t(kx) * nx + i];
    }
  });
  Shift best;
  double best_value = -INFINITY;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      CD sum = 0;
      for (int ky = 0; ky < H; ++ky) sum += ey[size_t(ky) * ny + j] * a[size_t(ky) * nx + i];
      if (sum.real() > best_value) best_value = sum.real(), best = {xs[i], ys[j]};
    }
  return best;
}

// A Tukey window: 1 in the middle, raised-cosine edges over `fraction` of each side. Apodising both
// images before correlating keeps the frame edges (which do not move with the content) from
// pulling the peak towards zero shift.
Plane apodised(const Plane& p, double fraction) {
  auto weight = [&](int i, int n) {
    double ramp = fraction * n;
    double d = std::min(i + 0.5, n - i - 0.5);
    return d >= ramp ? 1.0 : 0.5 - 0.5 * std::cos(std::numbers::pi * d / ramp);
  };
  std::vector<double> wx(p.width), wy(p.height);
  for (int x = 0; x < p.width; ++x) wx[x] = weight(x, p.width);
  for (int y = 0; y < p.height; ++y) wy[y] = weight(y, p.height);
  double mean = 0;
  for (float v : p.px) mean += v;
  mean /= double(p.size());
  Plane out(p.width, p.height);
  // The mean is taken out first so that the window itself does not become the strongest feature.
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) out.at(x, y) = float((p.at(x, y) - mean) * wx[x] * wy[y]);
  return out;
}

std::vector<double> grid(double centre, double half_width, int n) {
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i) g[i] = centre - half_width + 2 * half_width * i / (n - 1);
  return g;
}

}  // namespace

Shift estimate_shift(const std::vector<Plane>& moving, const std::vector<Plane>& reference) {
  if (moving.empty() || moving.size() != reference.size()) throw std::invalid_argument("estimate_shift: channel counts differ");
  const int W = moving[0].width, H = moving[0].height;
  Spectrum cross;
  for (size_t c = 0; c < moving.size(); ++c) {
    Spectrum m = forward_fft(apodised(moving[c], kTukeyFraction));
    Spectrum f = forward_fft(apodised(reference[c], kTukeyFraction));
    if (c == 0) cross = m;
    for_each_bin(cross, [&](int kx, int ky, Complex& v) {
      Complex p = m.at(kx, ky) * std::conj(f.at(kx, ky));
      v = c == 0 ? p : v + p;
    });
  }
  float peak_magnitude = 0;
  for (size_t i = 0; i < cross.bins.size(); ++i) peak_magnitude = std::max(peak_magnitude, std::abs(cross.bins[i]));
  // Bins this far below the strongest carry only rounding noise: leave them out rather than
  // normalise noise to unit weight.
  const float floor = peak_magnitude * 1e-7f;
  for_each_bin(cross, [&](int kx, int ky, Complex& v) {
    bool nyquist = (W % 2 == 0 && kx == W / 2) || (H % 2 == 0 && ky == H / 2);
    float a = std::abs(v);
    v = (nyquist || a <= floor) ? Complex(0.f) : v / a;
  });
  Plane surface = inverse_fft(cross);
  int bx = 0, by = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (surface.at(x, y) > surface.at(bx, by)) bx = x, by = y;
  // Peaks past the middle are negative shifts.
  double x0 = bx > W / 2 ? bx - W : bx, y0 = by > H / 2 ? by - H : by;
  Shift s = refine_on_grid(cross, grid(x0, 1.0, 41), grid(y0, 1.0, 41));
  s = refine_on_grid(cross, grid(s.dx, 0.05, 41), grid(s.dy, 0.05, 41));
  return refine_on_grid(cross, grid(s.dx, 0.0025, 21), grid(s.dy, 0.0025, 21));
}

Plane apply_shift(const Plane& p, Shift s) {
  Spectrum f = forward_fft(p);
  const int W = p.width, H = p.height;
  for_each_bin(f, [&](int kx, int ky, Complex& v) {
    CD px = (W % 2 == 0 && kx == W / 2) ? CD(std::cos(std::numbers::pi * s.dx)) : std::polar(1.0, -kTwoPi * kx * s.dx / W);
    int fy = signed_row_frequency(ky, H);
    CD py = (H % 2 == 0 && ky == H / 2) ? CD(std::cos(std::numbers::pi * s.dy)) : std::polar(1.0, -kTwoPi * fy * s.dy / H);
    v = Complex(CD(v) * px * py);
  });
  return inverse_fft(std::move(f));
}

}  // namespace sweep::post
