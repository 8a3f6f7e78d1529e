#include "study/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sweep::study {
namespace {

constexpr int kHeader = 34, kLeft = 150, kGap = 4;

struct Canvas {
  int w, h;
  std::vector<unsigned char> px;
  Canvas(int w_, int h_) : w(w_), h(h_), px(size_t(w_) * h_ * 3, 32) {}
  void blit(const std::vector<unsigned char>& tile, int tw, int th, int x0, int y0) {
    for (int y = 0; y < th; ++y)
      std::copy_n(&tile[size_t(y) * tw * 3], size_t(tw) * 3, &px[(size_t(y0 + y) * w + x0) * 3]);
  }
  void text(int x, int y, const std::string& s, int size) {
    const float white[3] = {1, 1, 1};
    draw_text(px, w, h, x, y, s, size, white);
  }
};

// Box-downsampled by `f` (1 or 2), R, G, B.
Image shrink(const Image& in, int f) {
  if (f == 1) return in;
  Image out(in.width / f, in.height / f, {"R", "G", "B"});
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        float s = 0;
        for (int j = 0; j < f; ++j)
          for (int i = 0; i < f; ++i) s += in.at(x * f + i, y * f + j, in.channel_index(out.channels[c]));
        out.at(x, y, c) = s / float(f * f);
      }
  return out;
}

Image rgb_of(const Image& in) {
  Image out(in.width, in.height, {"R", "G", "B"});
  for (int c = 0; c < 3; ++c) out.set_plane(c, in.plane(in.channel_index(out.channels[c])));
  return out;
}

// 2x nearest-neighbour magnification of the side x side square centred at (cx, cy) (clamped).
Image magnified_crop(const Image& in, double cx, double cy, int side) {
  Image out(2 * side, 2 * side, {"R", "G", "B"});
  int x0 = std::clamp(int(std::lround(cx)) - side / 2, 0, in.width - side);
  int y0 = std::clamp(int(std::lround(cy)) - side / 2, 0, in.height - side);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = in.at(x0 + x / 2, y0 + y / 2, c);
  return out;
}

std::vector<unsigned char> error_tile(const Image& a, const Image& truth) {
  std::vector<unsigned char> px(size_t(a.width) * a.height * 3);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      float e = 0;
      for (int c = 0; c < 3; ++c) e += (std::clamp(a.at(x, y, c), 0.f, 1.f) - truth.at(x, y, c)) / 3;
      auto v = (unsigned char)std::lround(std::clamp(0.5f + 4 * e, 0.f, 1.f) * 255);
      px[(size_t(y) * a.width + x) * 3] = px[(size_t(y) * a.width + x) * 3 + 1] = px[(size_t(y) * a.width + x) * 3 + 2] = v;
    }
  return px;
}

}  // namespace

void write_contact_sheet(const std::string& path, const Image& truth_in, const std::vector<ContactColumn>& columns,
                         const Region* crop) {
  const Image truth = rgb_of(truth_in);
  const int f = std::max(truth.width, truth.height) > 320 ? 2 : 1;
  const int tw = truth.width / f, th = truth.height / f, side = std::min(tw, th) / 2;
  const int rows = crop ? 4 : 3, cols = int(columns.size()) + 1;
  Canvas cv(kLeft + cols * (tw + kGap), kHeader + rows * (th + kGap));
  double cx = 0, cy = 0;
  if (crop) {
    int n = 0;
    for (int y = 0; y < truth.height; ++y)
      for (int x = 0; x < truth.width; ++x)
        if (crop->mask[size_t(y) * truth.width + x]) cx += x, cy += y, ++n;
    cx /= std::max(1, n), cy /= std::max(1, n);
  }
  auto row_y = [&](int r) { return kHeader + r * (th + kGap); };
  const char* row_names[] = {"blurred + noise", "deconvolved", "error x4", "crop x2"};
  for (int r = 0; r < rows; ++r) cv.text(8, row_y(r) + th / 2, row_names[r], 15);
  if (crop) cv.text(8, row_y(3) + th / 2 + 20, crop->name, 13);
  for (int col = 0; col < cols; ++col) {
    const int x0 = kLeft + col * (tw + kGap);
    if (col == 0) {
      cv.text(x0 + 4, 24, "ground truth", 17);
      auto t = encode_srgb8(shrink(truth, f));
      cv.blit(t, tw, th, x0, row_y(0));
      cv.blit(t, tw, th, x0, row_y(1));
      if (crop) cv.blit(encode_srgb8(magnified_crop(truth, cx, cy, side)), 2 * side, 2 * side, x0, row_y(3));
      continue;
    }
    const ContactColumn& c = columns[col - 1];
    char label[96];
    std::snprintf(label, sizeof label, "%s  %.2f dB", c.camera.c_str(), c.psnr);
    cv.text(x0 + 4, 24, label, 17);
    Image deconv = rgb_of(c.deconvolved);
    for (float& v : deconv.data) v = std::clamp(std::isfinite(v) ? v : 0.f, 0.f, 1.f);
    cv.blit(encode_srgb8(shrink(rgb_of(c.noisy), f)), tw, th, x0, row_y(0));
    cv.blit(encode_srgb8(shrink(deconv, f)), tw, th, x0, row_y(1));
    cv.blit(error_tile(shrink(deconv, f), shrink(c.truth ? rgb_of(*c.truth) : truth, f)), tw, th, x0, row_y(2));
    if (crop)
      cv.blit(encode_srgb8(magnified_crop(deconv, cx + c.crop_shift.dx, cy + c.crop_shift.dy, side)), 2 * side, 2 * side,
              x0, row_y(3));
  }
  write_rgb8(path, cv.w, cv.h, cv.px);
}

}  // namespace sweep::study
