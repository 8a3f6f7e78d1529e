// Wiener deconvolution against its defining properties and an independent direct DFT.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "post/convolve.h"
#include "post/deconvolve.h"
#include "post/image_prior.h"
#include "post/metrics.h"
#include "post/noise.h"
#include "post/psf.h"
#include "post_test_support.h"
#include "renderer/image_io.h"

using namespace sweep;
using namespace sweep::post;

namespace {

// A 3x3 kernel whose transfer function 0.6 + 0.2 (cos wx + cos wy) never drops below 0.2: inverting
// it amplifies float rounding by at most 5x.
Plane well_conditioned_psf() {
  Plane p(3, 3);
  p.at(1, 1) = 0.6f;
  p.at(0, 1) = p.at(2, 1) = p.at(1, 0) = p.at(1, 2) = 0.1f;
  return p;
}

double max_abs_diff(const Plane& a, const Plane& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(double(a.px[i]) - b.px[i]));
  return m;
}

Plane with_gaussian_noise(const Plane& p, double sigma, uint64_t seed) {
  Image img(p.width, p.height, {"Y"});
  img.data = p.px;
  add_noise(img, NoiseParams{sigma, std::nullopt, seed});
  return Plane(p.width, p.height, img.data);
}

}  // namespace

TEST_CASE("Wiener with sigma -> 0 inverts a noiseless circular blur to float precision", "[post][wiener]") {
  Plane x = test::natural_like_image(96, 80, 1);
  Plane psf = well_conditioned_psf();
  Plane y = convolve_plane(x, psf, Boundary::Periodic);
  // Float rounding in two FFTs is a few 1e-7 on [0,1] data; the inverse multiplies it by at most
  // 1/min|H| = 5, so 1e-5 is float precision here with a 4x margin.
  DeconvolveOptions exact;
  exact.wiener.prior = PriorKind::Constant;
  exact.wiener.nsr = 0.0;
  CHECK(max_abs_diff(deconvolve_plane(y, psf, exact), x) < 1e-5);
  DeconvolveOptions powerlaw;
  powerlaw.wiener.prior = PriorKind::PowerLaw;
  powerlaw.wiener.noise_sigma = 1e-9;  // N sigma^2 / P(f) ~ 1e-14: far below float resolution of |H|^2
  CHECK(max_abs_diff(deconvolve_plane(y, psf, powerlaw), x) < 1e-5);
}

TEST_CASE("With noise, Wiener beats both the blurred input and naive inverse filtering", "[post][wiener]") {
  Plane x = test::natural_like_image(128, 128, 2);
  Plane psf = test::disc_psf(4.0);  // its OTF has (near-)zeros: the naive inverse blows up there
  const double sigma = 0.01;
  Plane y = with_gaussian_noise(convolve_plane(x, psf, Boundary::Periodic), sigma, 7);
  DeconvolveOptions naive;
  naive.wiener.prior = PriorKind::Constant;
  naive.wiener.nsr = 0.0;
  double mse_blurred = mean_squared_error(y, x);
  double mse_naive = mean_squared_error(deconvolve_plane(y, psf, naive), x);
  for (PriorKind prior : {PriorKind::Constant, PriorKind::PowerLaw}) {
    DeconvolveOptions w;
    w.wiener.prior = prior;
    w.wiener.noise_sigma = sigma;
    double mse_wiener = mean_squared_error(deconvolve_plane(y, psf, w), x);
    INFO("prior " << int(prior) << ": wiener " << mse_wiener << ", blurred " << mse_blurred << ", naive " << mse_naive);
    CHECK(mse_wiener < mse_blurred);
    CHECK(mse_wiener < mse_naive);
  }
}

TEST_CASE("Constant-prior periodic Wiener is exactly conj(H) Y / (|H|^2 + K) (direct DFT check)", "[post][wiener]") {
  // Odd and even sizes, an asymmetric PSF of odd and even size: the origin convention
  // (pw/2, ph/2) is checked by the direct computation, which embeds the PSF on its own.
  const int W = 7, H = 6;
  const double K = 0.05;
  Plane y(W, H), psf(4, 3);
  for (int i = 0; i < W * H; ++i) y.px[i] = float(std::sin(0.7 * i) * 0.5 + 0.5);
  const float kern[12] = {0.02f, 0.05f, 0.01f, 0.03f, 0.10f, 0.30f, 0.15f, 0.04f, 0.06f, 0.12f, 0.08f, 0.04f};
  std::copy(kern, kern + 12, psf.px.begin());
  using CD = std::complex<double>;
  auto dft = [&](auto value_at) {  // direct 2-D DFT, e^{-2 pi i (kx x / W + ky y / H)}
    std::vector<CD> out(W * H);
    for (int ky = 0; ky < H; ++ky)
      for (int kx = 0; kx < W; ++kx)
        for (int yy = 0; yy < H; ++yy)
          for (int xx = 0; xx < W; ++xx)
            out[ky * W + kx] += value_at(xx, yy) * std::polar(1.0, -2 * std::numbers::pi * (double(kx) * xx / W + double(ky) * yy / H));
    return out;
  };
  std::vector<double> embedded(W * H, 0.0);
  for (int j = 0; j < psf.height; ++j)
    for (int i = 0; i < psf.width; ++i)
      embedded[((j - psf.height / 2 + H) % H) * W + (i - psf.width / 2 + W) % W] += psf.at(i, j);
  auto Hk = dft([&](int xx, int yy) { return embedded[yy * W + xx]; });
  auto Yk = dft([&](int xx, int yy) { return double(y.at(xx, yy)); });
  std::vector<CD> Xk(W * H);
  for (int k = 0; k < W * H; ++k) Xk[k] = std::conj(Hk[k]) * Yk[k] / (std::norm(Hk[k]) + K);
  Plane expected(W, H);
  for (int yy = 0; yy < H; ++yy)
    for (int xx = 0; xx < W; ++xx) {
      CD s = 0;
      for (int ky = 0; ky < H; ++ky)
        for (int kx = 0; kx < W; ++kx)
          s += Xk[ky * W + kx] * std::polar(1.0, 2 * std::numbers::pi * (double(kx) * xx / W + double(ky) * yy / H));
      expected.at(xx, yy) = float(s.real() / (W * H));
    }
  DeconvolveOptions o;
  o.wiener.prior = PriorKind::Constant;
  o.wiener.nsr = K;
  // Single-precision FFTs against double-precision sums on values of order 1: 1e-5 is ~100 float
  // ulps, far below any convention error (a one-pixel origin slip changes values by ~0.1).
  CHECK(max_abs_diff(deconvolve_plane(y, psf, o), expected) < 1e-5);

  // The same through deconvolve_image on a two-channel image: every channel is filtered alike and
  // the header keeps what it had.
  Image img(W, H, {"A", "B"});
  img.set_plane(0, y.px);
  img.set_plane(1, y.px);
  img.metadata["sweep:camera.A"] = 100;
  Image out = deconvolve_image(img, psf, o);
  CHECK(max_abs_diff(Plane(W, H, out.plane(1)), expected) < 1e-5);
  CHECK(out.metadata["sweep:camera.A"] == 100);
  CHECK(out.metadata["sweep:deconvolve.prior"] == "constant");
}

TEST_CASE("taper and pad boundaries stop edge ringing that a periodic filter makes on a non-periodic frame", "[post][wiener]") {
  // Blur a frame as a camera would (the scene continues past the edges: mirror-padded blur of a
  // larger image, then the centre cut out), and compare the error near the frame edges.
  Plane big = test::natural_like_image(160, 160, 3);
  Plane psf = test::disc_psf(3.0);
  Plane blurred_big = convolve_plane(big, psf, Boundary::Pad);
  Frame centre{16, 16, 128, 128};
  Plane x = crop(big, centre), y = crop(blurred_big, centre);
  auto error = [&](Boundary b) {
    DeconvolveOptions o;
    o.boundary = b;
    o.wiener.prior = PriorKind::Constant;
    o.wiener.nsr = 1e-3;
    return mean_squared_error(deconvolve_plane(y, psf, o), x);
  };
  double periodic = error(Boundary::Periodic), pad = error(Boundary::Pad), taper = error(Boundary::Taper);
  INFO("MSE periodic " << periodic << ", pad " << pad << ", taper " << taper);
  // A factor 2 is a clear margin: the wrap-around jump of a 1/f image rings over the whole frame.
  CHECK(taper < periodic / 2);
  CHECK(pad < periodic / 2);
}

TEST_CASE("Richardson-Lucy sharpens a noiseless blur", "[post][rl]") {
  Plane x = test::natural_like_image(64, 64, 4);
  Plane psf = test::disc_psf(2.0);
  Plane y = convolve_plane(x, psf, Boundary::Periodic);
  DeconvolveOptions o;
  o.method = DeconvMethod::RichardsonLucy;
  o.rl_iterations = 100;
  double rl = mean_squared_error(deconvolve_plane(y, psf, o), x), blurred = mean_squared_error(y, x);
  INFO("MSE RL " << rl << ", blurred " << blurred);
  CHECK(rl < 0.5 * blurred);
}

TEST_CASE("the power-law prior recovers the spectrum slope of its input", "[post][wiener]") {
  // natural_like_image has DFT amplitude 1/|f| with random phases, so E|X(f)|^2 ~ |f|^-2: gamma = 2.
  // The fit sees it through a blur (divided out by mean |H|^2 per band) and noise (subtracted);
  // the band averages of 256^2 bins scatter by a few per cent, which moves the slope by < 0.1,
  // so 0.15 is the tolerance.
  Plane x = test::natural_like_image(256, 256, 14);
  Plane psf = test::disc_psf(2.0);
  const double sigma = 1e-3;
  Plane y = with_gaussian_noise(convolve_plane(x, psf, Boundary::Periodic), sigma, 15);
  Spectrum otf = optical_transfer_function(psf, 256, 256);
  PowerLawSpectrum p = estimate_power_law(forward_fft(y), otf, double(y.size()) * sigma * sigma, std::nullopt);
  INFO("gamma " << p.gamma << " from " << p.bands_used << " bands");
  CHECK(p.gamma == Approx(2.0).margin(0.15));
  CHECK(p.bands_used >= 10);
  // With gamma given, only c is fitted and gamma is kept as given.
  CHECK(estimate_power_law(forward_fft(y), otf, double(y.size()) * sigma * sigma, 2.5).gamma == 2.5);
}
