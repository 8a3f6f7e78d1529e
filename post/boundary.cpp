#include "post/boundary.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "post/convolve.h"
#include "renderer/error.h"

namespace sweep::post {

Boundary parse_boundary(const std::string& name, const std::string& flag) {
  if (name == "periodic") return Boundary::Periodic;
  if (name == "pad") return Boundary::Pad;
  if (name == "taper") return Boundary::Taper;
  throw InputError(flag + ": unknown boundary \"" + name + "\" (periodic, pad or taper)");
}

const char* boundary_name(Boundary b) {
  switch (b) {
    case Boundary::Periodic: return "periodic";
    case Boundary::Pad: return "pad";
    case Boundary::Taper: return "taper";
  }
  return "?";
}

Frame extended_frame(int width, int height, int psf_w, int psf_h, Boundary boundary, int* ext_w, int* ext_h) {
  if (boundary == Boundary::Pad) {
    // The mirror extension is periodic with period 2W x 2H: on that grid the wrap-around is seamless.
    *ext_w = 2 * width;
    *ext_h = 2 * height;
    return Frame{width / 2, height / 2, width, height};
  }
  // A margin of the PSF radius plus one pixel on each side keeps the blur of the frame from
  // reaching round to the other side; the taper hides the seam where the two margins meet.
  int mx = psf_w / 2 + 1, my = psf_h / 2 + 1;
  *ext_w = fft_friendly_size(width + 2 * mx);
  *ext_h = fft_friendly_size(height + 2 * my);
  return Frame{(*ext_w - width) / 2, (*ext_h - height) / 2, width, height};
}

static int reflect_index(int i, int n) {
  int period = 2 * n;
  int m = ((i % period) + period) % period;
  return m < n ? m : period - 1 - m;
}

Plane reflect_extend(const Plane& p, const Frame& f, int ext_w, int ext_h) {
  Plane out(ext_w, ext_h);
  for (int y = 0; y < ext_h; ++y) {
    int sy = reflect_index(y - f.y0, p.height);
    for (int x = 0; x < ext_w; ++x) out.at(x, y) = p.at(reflect_index(x - f.x0, p.width), sy);
  }
  return out;
}

// Weight along one axis: 1 inside [lo, lo + n), falling as a raised cosine to 0 at the seam, which
// sits in the middle of the combined margin (the two margins meet through the wrap-around).
static std::vector<float> taper_weights(int lo, int n, int ext) {
  std::vector<float> w(ext, 1.f);
  int margin = ext - n;
  if (margin <= 0) return w;
  for (int i = 0; i < margin; ++i) {
    // i counts pixels after the frame's last one, wrapping round to the frame's first.
    double u = double(i + 1) / double(margin + 1);       // (0, 1) across the margin
    double v = 0.5 + 0.5 * std::cos(2 * std::numbers::pi * u);  // 1 at both frame edges, 0 mid-margin
    w[(lo + n + i) % ext] = float(v);
  }
  return w;
}

Plane taper_margins(const Plane& e, const Frame& f, const Spectrum& otf) {
  Plane blurred = convolve_periodic(e, otf);
  std::vector<float> wx = taper_weights(f.x0, f.width, e.width);
  std::vector<float> wy = taper_weights(f.y0, f.height, e.height);
  Plane out(e.width, e.height);
  for (int y = 0; y < e.height; ++y)
    for (int x = 0; x < e.width; ++x) {
      float w = wx[x] * wy[y];
      out.at(x, y) = w * e.at(x, y) + (1.f - w) * blurred.at(x, y);
    }
  return out;
}

Plane crop(const Plane& p, const Frame& f) {
  Plane out(f.width, f.height);
  for (int y = 0; y < f.height; ++y)
    std::copy_n(&p.px[size_t(y + f.y0) * p.width + f.x0], f.width, &out.px[size_t(y) * f.width]);
  return out;
}

}  // namespace sweep::post
