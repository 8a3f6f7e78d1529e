#include "post/wiener.h"

#include <cmath>

#include "post/image_prior.h"
#include "post/spectral_ops.h"

namespace sweep::post {

static double variance(const Plane& p) {
  double mean = 0, sq = 0;
  for (float v : p.px) mean += v;
  mean /= double(p.size());
  for (float v : p.px) sq += (v - mean) * (v - mean);
  return sq / double(p.size());
}

Plane wiener_deconvolve_periodic(const Plane& y, const Spectrum& otf, const WienerParams& params, nlohmann::json* report) {
  Spectrum s = forward_fft(y);
  const double sigma = params.noise_sigma.value_or(0.0);
  if (params.prior == PriorKind::Constant) {
    double k;
    if (params.nsr) {
      k = *params.nsr;
    } else {
      double signal = std::max(variance(y) - sigma * sigma, 1e-12);
      k = sigma * sigma / signal;
    }
    const float kf = float(k);
    for_each_bin(s, [&](int kx, int ky, Complex& v) {
      Complex h = otf.at(kx, ky);
      float denom = std::norm(h) + kf;
      v = denom > 0 ? std::conj(h) * v / denom : Complex(0.f);  // nsr = 0 at an exact OTF zero
    });
    if (report) *report = {{"prior", "constant"}, {"nsr", k}};
  } else {
    const double noise_power = double(y.size()) * sigma * sigma;
    PowerLawSpectrum prior = estimate_power_law(s, otf, noise_power, params.gamma);
    for_each_bin(s, [&](int kx, int ky, Complex& v) {
      Complex h = otf.at(kx, ky);
      double f = bin_frequency(s, kx, ky);
      double k = f > 0 ? noise_power / prior.power(f) : 0.0;
      double denom = std::norm(h) + k;
      // Only reachable with sigma = 0 at an exact OTF zero: no information there, so no estimate.
      v = denom > 0 ? Complex(std::conj(h) * v / float(denom)) : Complex(0.f);
    });
    if (report)
      *report = {{"prior", "powerlaw"}, {"powerlaw_c", prior.c}, {"powerlaw_gamma", prior.gamma},
                 {"powerlaw_bands", prior.bands_used}};
  }
  return inverse_fft(std::move(s));
}

}  // namespace sweep::post
