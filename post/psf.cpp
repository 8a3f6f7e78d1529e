#include "post/psf.h"

#include <cmath>

#include "renderer/error.h"
#include "renderer/image_io.h"

namespace sweep::post {

Plane read_psf(const std::string& path) {
  Image img = read_image(path);
  int c = img.channel_index("Y");
  if (c < 0 && img.nchannels() == 1) c = 0;
  if (c < 0) throw InputError(path + ": PSF needs a channel \"Y\" or exactly one channel");
  Plane p(img.width, img.height, img.plane(c));
  double sum = 0;
  for (float v : p.px) {
    if (!std::isfinite(v)) throw InputError(path + ": PSF holds a non-finite value");
    sum += v;
  }
  if (!(sum > 0)) throw InputError(path + ": PSF sums to " + std::to_string(sum) + ", expected a positive (unit) sum");
  return p;
}

Plane embed_psf_at_origin(const Plane& psf, int width, int height) {
  Plane out(width, height);
  const int ox = psf.width / 2, oy = psf.height / 2;
  for (int y = 0; y < psf.height; ++y) {
    int ty = ((y - oy) % height + height) % height;
    for (int x = 0; x < psf.width; ++x) {
      int tx = ((x - ox) % width + width) % width;
      out.at(tx, ty) += psf.at(x, y);
    }
  }
  return out;
}

Spectrum optical_transfer_function(const Plane& psf, int width, int height) {
  return forward_fft(embed_psf_at_origin(psf, width, height));
}

}  // namespace sweep::post
