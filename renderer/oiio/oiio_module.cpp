// The OpenImageIO side of image I/O, built as a module that renderer/image_io.cpp loads with
// dlopen only when a file is not EXR (PNG previews, textures, test photographs). Debian's OIIO
// links some 260 shared libraries whose loading costs most of a second; commands that touch only
// EXR files (render, psf, deconvolve, metrics, ...) never pay it.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>

#include "renderer/image_io.h"

namespace {

// libpng, which OIIO wraps, prints its own error to stderr before OIIO reports it (two extra
// lines before Sweep's one-line message, and the same text is in OIIO's message anyway). While a
// file is opened or decoded, stderr points at /dev/null; the mutex keeps concurrent readers (the
// Python module's threads) from restoring each other's descriptor.
class QuietStderr {
 public:
  QuietStderr() : lock_(mutex()) {
    std::fflush(stderr);
    int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null < 0) return;
    saved_ = ::dup(2);
    if (saved_ >= 0) ::dup2(null, 2);
    ::close(null);
  }
  ~QuietStderr() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  int saved_ = -1;
};

}  // namespace

extern "C" {

// Reads any format OIIO knows into `out` as float; on failure returns false with a message.
bool sweep_oiio_read(const char* path, sweep::Image* out, std::string* err) {
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    *err = OIIO::geterror();
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  *out = sweep::Image(spec.width, spec.height, spec.channelnames);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out->data.data())) {
    *err = in->geterror();
    return false;
  }
  in->close();
  return true;
}

// The size a file's header claims, without decoding it (so a caller can refuse an image too large
// to allocate before the decoder allocates it).
bool sweep_oiio_probe(const char* path, int* width, int* height, int* channels, std::string* err) {
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    *err = OIIO::geterror();
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  *width = spec.width, *height = spec.height, *channels = spec.nchannels;
  in->close();
  return true;
}

// Encodes an 8-bit RGB image, in the format `name`'s extension names (PNG for previews), into
// memory. The core writes the bytes itself: libpng's stdio writes do not report a full disk, so a
// file OIIO wrote could be truncated with every call returning true.
bool sweep_oiio_encode_rgb8(const char* name, int width, int height, const unsigned char* rgb,
                            std::vector<unsigned char>* out, std::string* err) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  auto o = OIIO::ImageOutput::create(name);
  if (!o) {
    *err = OIIO::geterror();
    return false;
  }
  if (!o->supports("ioproxy")) {
    *err = std::string("OpenImageIO's ") + o->format_name() + " writer cannot write to memory";
    return false;
  }
  OIIO::Filesystem::IOVecOutput vec(*out);
  if (!o->set_ioproxy(&vec) || !o->open(name, spec)) {
    *err = o->geterror();
    return false;
  }
  bool ok = o->write_image(OIIO::TypeDesc::UINT8, rgb);
  ok = o->close() && ok;
  if (!ok) *err = o->geterror();
  return ok;
}

// Draws text into an interleaved 8-bit RGB buffer in place. OIIO looks the font up by name in its
// font search path (/usr/share/fonts among them).
bool sweep_oiio_render_text(unsigned char* rgb, int width, int height, int x, int y, const char* text, int size,
                            const float* colour) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  OIIO::ImageBuf buf(spec, rgb);
  for (const char* font : {"DejaVuSans", "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"})
    if (OIIO::ImageBufAlgo::render_text(buf, x, y, text, size, font, {colour, 3})) return true;
  return false;
}
}
