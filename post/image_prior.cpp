#include "post/image_prior.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "post/spectral_ops.h"

namespace sweep::post {

double PowerLawSpectrum::power(double f) const {
  return f > 0 ? c * std::pow(f, -gamma) : std::numeric_limits<double>::infinity();
}

PowerLawSpectrum estimate_power_law(const Spectrum& y, const Spectrum& h, double noise_power,
                                    std::optional<double> fixed_gamma) {
  // Bands from the lowest non-zero frequency to Nyquist along the diagonal, 4 per octave.
  const double fmin = 1.0 / std::max(y.width, y.height), fmax = std::sqrt(0.5);
  const int nbands = std::max(1, int(std::ceil(4 * std::log2(fmax / fmin))) + 1);
  std::vector<double> sum_y(nbands, 0), sum_h(nbands, 0), sum_f(nbands, 0);
  std::vector<long> count(nbands, 0);
  for (int ky = 0; ky < y.height; ++ky)
    for (int kx = 0; kx < y.cols(); ++kx) {
      double f = bin_frequency(y, kx, ky);
      if (f <= 0) continue;
      int b = std::clamp(int(std::floor(4 * std::log2(f / fmin))), 0, nbands - 1);
      sum_y[b] += std::norm(y.at(kx, ky));
      sum_h[b] += std::norm(h.at(kx, ky));
      sum_f[b] += std::log(f);
      count[b]++;
    }
  std::vector<double> lf, lp;
  for (int b = 0; b < nbands; ++b) {
    if (count[b] == 0) continue;
    double my = sum_y[b] / count[b], mh = sum_h[b] / count[b];
    if (my > 4 * noise_power && mh > 1e-3 && my > noise_power) {
      lf.push_back(sum_f[b] / count[b]);
      lp.push_back(std::log((my - noise_power) / mh));
    }
  }
  PowerLawSpectrum out;
  out.bands_used = int(lf.size());
  if (lf.empty()) {
    // Nothing stands above the noise: a flat guess that makes the filter cautious everywhere.
    out.gamma = fixed_gamma.value_or(2.0);
    out.c = noise_power;
    return out;
  }
  const double n = double(lf.size());
  double mean_f = 0, mean_p = 0;
  for (size_t i = 0; i < lf.size(); ++i) mean_f += lf[i] / n, mean_p += lp[i] / n;
  if (fixed_gamma) {
    out.gamma = *fixed_gamma;
  } else if (lf.size() >= 3) {
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < lf.size(); ++i) sxy += (lf[i] - mean_f) * (lp[i] - mean_p), sxx += (lf[i] - mean_f) * (lf[i] - mean_f);
    out.gamma = std::clamp(sxx > 0 ? -sxy / sxx : 2.0, 0.5, 4.0);
  } else {
    out.gamma = 2.0;
  }
  // With gamma fixed, the least-squares log c is the mean of log P + gamma log f.
  out.c = std::exp(mean_p + out.gamma * mean_f);
  return out;
}

}  // namespace sweep::post
