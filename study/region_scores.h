// Scores of an image against the ground truth, over the frame and per object, on [0, 1] data:
// PSNR = -10 log10(MSE) with the MSE over the region's pixels and the R, G, B channels, and SSIM
// (post/metrics.h) averaged over the windows centred in the region and over the channels. The
// assessed image is clamped to [0, 1] first (a display cannot show more, and a deconvolution's
// overshoot at edges would otherwise count twice).
//
// Regions: `frame` is the image without `crop` pixels at each edge (SSIM windows must fit, and a
// taper-boundary deconvolution is least exact there); an object's region is the set of pixels it
// covers fully in the ground truth, i.e. whose mean objectId over the pixel's samples is exactly
// its index (an edge pixel that mixes it with anything else has a fractional id), inside the
// same crop.
//
// Shift: a region can be scored against the truth moved by a shift (dx, dy) px (result(x) ~
// truth(x - shift)), the residual that --register finds; the mask moves with it (rounded to whole
// pixels). (Where a focus sweep puts a moving object, at its in-focus time, is handled by scoring
// against a ground truth rendered there: study/compare.h.)
#pragma once
#include <string>
#include <vector>

#include "post/plane.h"
#include "post/registration.h"
#include "renderer/image_io.h"

namespace sweep::study {

struct Region {
  std::string name;          // "frame" or an object name
  std::vector<uint8_t> mask;  // width x height, 1 = in the region
  int pixels = 0;
};

// The frame region and one region per object index 0..names.size()-1 (objects covering fewer than
// `min_pixels` fully are left out: too few to score).
std::vector<Region> score_regions(const Image& ground_truth, const std::vector<std::string>& names, int crop,
                                  int min_pixels = 64);

struct Score {
  double psnr = 0, ssim = 0;
  post::Shift shift;
};

// `image` and `truth` with R, G, B channels of the same size.
Score score_region(const Image& image, const Image& truth, const Region& region, post::Shift shift = {});

// The shift d (px, |dx|, |dy| <= search_px) that minimises the region's MSE between image(x + d)
// and truth(x): what --register removes, so image(x) ~ truth(x - d). An exhaustive search over
// whole pixels (phase correlation over a bounding box would lock onto a static background seen
// around a moving object), refined by a parabola through the minimum along each axis.
post::Shift register_region(const Image& image, const Image& truth, const Region& region, double search_px);

}  // namespace sweep::study
