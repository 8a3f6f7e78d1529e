#include "study/region_scores.h"

#include <algorithm>
#include <cmath>

#include "post/metrics.h"

namespace sweep::study {
namespace {

using post::Plane;

std::vector<Plane> rgb_planes(const Image& img, bool clamp) {
  std::vector<Plane> out;
  for (const char* c : {"R", "G", "B"}) {
    int i = img.channel_index(c);
    Plane p(img.width, img.height, img.plane(i < 0 ? 0 : i));
    if (clamp)
      for (float& v : p.px) v = std::clamp(std::isfinite(v) ? v : 0.f, 0.f, 1.f);
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<uint8_t> shifted_mask(const Region& r, int w, int h, post::Shift s) {
  const int dx = int(std::lround(s.dx)), dy = int(std::lround(s.dy));
  if (dx == 0 && dy == 0) return r.mask;
  std::vector<uint8_t> m(r.mask.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int sx = x - dx, sy = y - dy;
      if (sx >= 0 && sy >= 0 && sx < w && sy < h) m[size_t(y) * w + x] = r.mask[size_t(sy) * w + sx];
    }
  return m;
}

}  // namespace

std::vector<Region> score_regions(const Image& gt, const std::vector<std::string>& names, int crop, int min_pixels) {
  const int w = gt.width, h = gt.height, id = gt.channel_index("objectId");
  auto inside = [&](int x, int y) { return x >= crop && y >= crop && x < w - crop && y < h - crop; };
  std::vector<Region> out;
  Region frame{"frame", std::vector<uint8_t>(size_t(w) * h, 0), 0};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (inside(x, y)) frame.mask[size_t(y) * w + x] = 1, ++frame.pixels;
  out.push_back(frame);
  if (id < 0) return out;
  for (size_t k = 0; k < names.size(); ++k) {
    Region r{names[k], std::vector<uint8_t>(size_t(w) * h, 0), 0};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (inside(x, y) && gt.at(x, y, id) == float(k)) r.mask[size_t(y) * w + x] = 1, ++r.pixels;
    if (r.pixels >= min_pixels) out.push_back(std::move(r));
  }
  return out;
}

Score score_region(const Image& image, const Image& truth, const Region& region, post::Shift shift) {
  const int w = truth.width, h = truth.height;
  auto a = rgb_planes(image, true), b = rgb_planes(truth, false);
  if (shift.dx != 0 || shift.dy != 0)
    for (auto& p : b) p = post::apply_shift(p, shift);
  std::vector<uint8_t> mask = shifted_mask(region, w, h, shift);
  double se = 0, ssim_sum = 0;
  size_t n = 0, nw = 0;
  for (size_t c = 0; c < 3; ++c) {
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask[i]) {
        double d = double(a[c].px[i]) - b[c].px[i];
        se += d * d, ++n;
      }
    Plane map = post::ssim_map(a[c], b[c]);
    for (int y = 0; y < map.height; ++y)
      for (int x = 0; x < map.width; ++x)
        if (mask[size_t(y + 5) * w + x + 5]) ssim_sum += map.at(x, y), ++nw;
  }
  Score s;
  s.psnr = post::psnr_from_mse(n ? se / double(n) : 0);
  s.ssim = nw ? ssim_sum / double(nw) : 0;
  s.shift = shift;
  return s;
}

post::Shift register_region(const Image& image, const Image& truth, const Region& region, double search_px) {
  const int w = truth.width, h = truth.height, R = std::max(1, int(std::ceil(search_px)));
  auto a = rgb_planes(image, true), b = rgb_planes(truth, false);
  std::vector<int> idx;
  for (size_t i = 0; i < region.mask.size(); ++i)
    if (region.mask[i]) idx.push_back(int(i));
  if (idx.empty()) return {};
  // MSE over the region between image(x + d) and truth(x), for every whole-pixel d in the window;
  // pixels that d moves off the film are left out.
  auto mse = [&](int dx, int dy) {
    double se = 0;
    size_t n = 0;
    for (int i : idx) {
      int x = i % w + dx, y = i / w + dy;
      if (x < 0 || y < 0 || x >= w || y >= h) continue;
      for (int c = 0; c < 3; ++c) {
        double d = double(a[c].at(x, y)) - b[c].px[size_t(i)];
        se += d * d;
      }
      ++n;
    }
    return n ? se / double(n) : 1e30;
  };
  std::vector<double> grid(size_t(2 * R + 1) * (2 * R + 1));
  int best = 0;
  for (int dy = -R; dy <= R; ++dy)
    for (int dx = -R; dx <= R; ++dx) {
      size_t k = size_t(dy + R) * (2 * R + 1) + (dx + R);
      grid[k] = mse(dx, dy);
      if (grid[k] < grid[size_t(best)]) best = int(k);
    }
  const int bx = best % (2 * R + 1) - R, by = best / (2 * R + 1) - R;
  // Sub-pixel: the vertex of the parabola through the minimum and its two neighbours, per axis.
  auto vertex = [](double m, double c, double p) {
    double den = m - 2 * c + p;
    return den > 0 ? std::clamp(0.5 * (m - p) / den, -0.5, 0.5) : 0.0;
  };
  auto at = [&](int dx, int dy) {
    if (std::abs(dx) > R || std::abs(dy) > R) return mse(dx, dy);
    return grid[size_t(dy + R) * (2 * R + 1) + (dx + R)];
  };
  const double c = at(bx, by);
  return post::Shift{bx + vertex(at(bx - 1, by), c, at(bx + 1, by)), by + vertex(at(bx, by - 1), c, at(bx, by + 1))};
}

}  // namespace sweep::study
