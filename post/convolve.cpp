#include "post/convolve.h"

#include "post/psf.h"
#include "post/spectral_ops.h"

namespace sweep::post {

Plane convolve_periodic(const Plane& x, const Spectrum& otf) {
  Spectrum s = forward_fft(x);
  for_each_bin(s, [&](int kx, int ky, Complex& v) { v *= otf.at(kx, ky); });
  return inverse_fft(std::move(s));
}

Plane convolve_plane(const Plane& x, const Plane& psf, Boundary boundary) {
  if (boundary == Boundary::Periodic) return convolve_periodic(x, optical_transfer_function(psf, x.width, x.height));
  int ew, eh;
  Frame f = extended_frame(x.width, x.height, psf.width, psf.height, Boundary::Pad, &ew, &eh);
  Plane e = reflect_extend(x, f, ew, eh);
  return crop(convolve_periodic(e, optical_transfer_function(psf, ew, eh)), f);
}

}  // namespace sweep::post
