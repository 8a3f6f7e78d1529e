// The PSF check of a camera comparison: a point source rendered by the camera against the
// analytic PSF the deconvolution uses. Any disagreement in shape or position is a bug in one of
// the two (the renderer or the PSF generator), so the check reports it rather than hiding it.
//
// The source is an emitting disc `diameter_px` across in the image (a point would be hit by too
// few camera rays to converge), so the reference is the analytic PSF convolved with that disc's
// pixel footprint. Two renders with seeds seed and seed + 1 at spp/2 each give the estimate (their
// mean) and its Monte Carlo error: (a - b)/2 has the distribution of the mean's noise, so
// L1_mc = sum |a - b| / 2 and centroid_mc = |c(a) - c(b)| / 2 are the error levels the L1 and
// centroid differences against the analytic PSF are to be judged by.
#pragma once
#include <cstdint>

#include "camera/focus_sweep_psf.h"
#include "post/plane.h"
#include "renderer/scene.h"

namespace sweep::study {

struct PsfCheckOptions {
  int spp = 1024;          // in all, over the two seeds
  uint64_t seed = 0;
  int threads = 0;
  double diameter_px = 6;  // of the emitting disc's image
};

struct PsfCheck {
  int size = 0;                       // film and PSF grid side (odd)
  double l1 = 0, l1_mc = 0;           // sum |rendered - analytic|, and its MC level
  double centroid[2] = {0, 0};        // rendered minus analytic centroid, px (x right, y down)
  double centroid_mc = 0;             // MC error of the rendered centroid, px
  double cpu_seconds = 0;
  post::Plane rendered, analytic;     // both unit sum
};

// `camera_scene` is a loaded camera_scene_json; `psf` the analytic parameters (A, w, T, bokeh, s,
// m) whose PSF is checked (its size is replaced by the check's).
PsfCheck check_psf(const Scene& camera_scene, PsfParams psf, const PsfCheckOptions& opts);

}  // namespace sweep::study
