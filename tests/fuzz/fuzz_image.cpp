// libFuzzer target (issue #13): an image file's bytes as the post commands read them (convolve,
// deconvolve, metrics, psf: read_image's header-size check before decoding, OpenEXR for .exr and
// the OpenImageIO module for the rest, the finiteness check), then as a PSF (read_psf) and, when
// both are small, one padded convolution of the image by the PSF. The file's extension follows the
// input's magic number, as a user's file would be named, so each codec sees its own format. Bad
// input must be an InputError; anything else is a finding. Built with -DSWEEP_FUZZ=ON.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "post/convolve.h"
#include "post/psf.h"
#include "renderer/error.h"
#include "renderer/image_io.h"

namespace {

const char* extension_for(const uint8_t* d, size_t n) {
  auto starts = [&](const char* magic, size_t m) { return n >= m && std::memcmp(d, magic, m) == 0; };
  if (starts("\x76\x2f\x31\x01", 4)) return ".exr";
  if (starts("\x89PNG", 4)) return ".png";
  if (starts("\xff\xd8", 2)) return ".jpg";
  if (starts("II*", 3) || starts("MM\0*", 4)) return ".tif";
  if (starts("#?", 2)) return ".hdr";
  if (starts("P", 1)) return ".ppm";
  return ".png";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = "/tmp/sweep-fuzz-image-" + std::to_string(getpid()) + extension_for(data, size);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    sweep::Image img = sweep::read_image(path);
    if (std::string bad = sweep::first_nonfinite_pixel(img); !bad.empty()) throw sweep::InputError(bad);
    sweep::post::Plane psf = sweep::post::read_psf(path);
    if (img.nchannels() > 0 && size_t(img.width) * img.height <= 64 * 64 && size_t(psf.width) * psf.height <= 16 * 16) {
      sweep::post::Plane x(img.width, img.height, img.plane(0));
      sweep::post::convolve_plane(x, psf, sweep::post::Boundary::Pad);
    }
  } catch (const sweep::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
