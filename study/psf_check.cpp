#include "study/psf_check.h"

#include <algorithm>
#include <cmath>

#include "renderer/api.h"
#include "study/compare_scenes.h"

namespace sweep::study {
namespace {

using post::Plane;

// Pixel masses of a disc of diameter d px centred on the centre of pixel (n/2, n/2), by 16 x 16
// sub-samples a pixel (the edge pixels' error is far below the check's MC level).
Plane disc_footprint(int n, double d) {
  Plane p(n, n);
  const int sub = 16;
  const double c = n / 2 + 0.5, r2 = 0.25 * d * d;
  double sum = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      int hits = 0;
      for (int j = 0; j < sub; ++j)
        for (int i = 0; i < sub; ++i) {
          double dx = x + (i + 0.5) / sub - c, dy = y + (j + 0.5) / sub - c;
          hits += dx * dx + dy * dy <= r2;
        }
      p.at(x, y) = float(hits);
      sum += hits;
    }
  for (float& v : p.px) v = float(v / sum);
  return p;
}

// Linear (zero-padded) convolution of a with a kernel whose origin is its centre pixel, same size.
Plane convolve_same(const Plane& a, const Plane& k) {
  Plane out(a.width, a.height);
  const int kc = k.width / 2;
  for (int ky = 0; ky < k.height; ++ky)
    for (int kx = 0; kx < k.width; ++kx) {
      float w = k.at(kx, ky);
      if (w == 0) continue;
      for (int y = 0; y < a.height; ++y) {
        int sy = y - (ky - kc);
        if (sy < 0 || sy >= a.height) continue;
        for (int x = 0; x < a.width; ++x) {
          int sx = x - (kx - kc);
          if (sx >= 0 && sx < a.width) out.at(x, y) += w * a.at(sx, sy);
        }
      }
    }
  return out;
}

Plane unit_sum(Plane p) {
  double s = 0;
  for (float v : p.px) s += v;
  if (s > 0)
    for (float& v : p.px) v = float(v / s);
  return p;
}

void centroid(const Plane& p, double c[2]) {
  double sx = 0, sy = 0, s = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      double v = p.at(x, y);
      s += v, sx += v * x, sy += v * y;
    }
  c[0] = s > 0 ? sx / s : 0, c[1] = s > 0 ? sy / s : 0;
}

}  // namespace

PsfCheck check_psf(const Scene& camera_scene, PsfParams psf, const PsfCheckOptions& opts) {
  PsfCheck out;
  // The largest bokeh the exposure makes (diameter A (S/2 + |s|)), the motion, the source disc
  // and a margin of a few pixels.
  CameraDictionary d = *camera_scene.camera->dictionary();
  double radius = 0.5 * d.A * (0.5 * d.S + std::abs(psf.s)) + 0.5 * std::hypot(psf.m.x, psf.m.y) * psf.T +
                  0.5 * opts.diameter_px + 4;
  out.size = std::max(33, 2 * int(std::ceil(radius)) + 1);
  psf.width = psf.height = out.size;
  Image analytic = render_psf(psf);
  out.analytic = unit_sum(convolve_same(Plane(out.size, out.size, analytic.plane(0)), disc_footprint(out.size, opts.diameter_px)));

  const int half_spp = std::max(1, opts.spp / 2);
  auto scene = load_scene_json(point_source_json(camera_scene, out.size, opts.diameter_px, half_spp),
                               camera_scene.file, {});
  Plane half[2];
  for (int k = 0; k < 2; ++k) {
    RenderOptions ro;
    ro.seed = opts.seed + uint64_t(k);
    ro.threads = opts.threads;
    RenderResult r = render_image(*scene, ro);
    out.cpu_seconds += r.cpu_seconds;
    half[k] = unit_sum(Plane(out.size, out.size, r.image.plane(r.image.channel_index("G"))));  // Y of XYZ
  }
  out.rendered = Plane(out.size, out.size);
  for (size_t i = 0; i < out.rendered.size(); ++i) {
    out.rendered.px[i] = 0.5f * (half[0].px[i] + half[1].px[i]);
    out.l1 += std::abs(double(out.rendered.px[i]) - out.analytic.px[i]);
    out.l1_mc += 0.5 * std::abs(double(half[0].px[i]) - half[1].px[i]);
  }
  double cr[2], ca[2], c0[2], c1[2];
  centroid(out.rendered, cr), centroid(out.analytic, ca), centroid(half[0], c0), centroid(half[1], c1);
  out.centroid[0] = cr[0] - ca[0], out.centroid[1] = cr[1] - ca[1];
  out.centroid_mc = 0.5 * std::hypot(c0[0] - c1[0], c0[1] - c1[1]);
  return out;
}

}  // namespace sweep::study
