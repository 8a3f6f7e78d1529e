#include "post/richardson_lucy.h"

#include <algorithm>

#include "post/convolve.h"
#include "post/spectral_ops.h"

namespace sweep::post {

Plane richardson_lucy_periodic(const Plane& y, const Spectrum& otf, int iterations) {
  Plane observed = y;
  for (float& v : observed.px) v = std::max(v, 0.f);
  // Correlation with the PSF is convolution with its mirror image: conj(H) in frequency.
  Spectrum otf_adjoint = otf;
  for_each_bin(otf_adjoint, [](int, int, Complex& v) { v = std::conj(v); });
  Plane x = observed;
  // Ratios below this are treated as 0/0 (dark pixels carry no information to divide by).
  constexpr float kTiny = 1e-12f;
  for (int it = 0; it < iterations; ++it) {
    Plane predicted = convolve_periodic(x, otf);
    Plane ratio(y.width, y.height);
    for (size_t i = 0; i < ratio.size(); ++i)
      ratio.px[i] = predicted.px[i] > kTiny ? observed.px[i] / predicted.px[i] : 0.f;
    Plane correction = convolve_periodic(ratio, otf_adjoint);
    for (size_t i = 0; i < x.size(); ++i) x.px[i] = std::max(0.f, x.px[i] * correction.px[i]);
  }
  return x;
}

}  // namespace sweep::post
