// The contact sheet of `sweep compare`, laid out like the paper's Fig. 9/10: one column per
// camera (after a ground-truth column), rows top to bottom: the noisy blurred input, the
// deconvolution, its error against the column's ground truth (grey = 0, 4x amplified: 0.5 + 4 (x - truth)),
// and a 2x magnified crop of the deconvolution around one object. Each column is labelled with
// its camera and frame PSNR. Films wider than 320 px are shown at half size (the crop row at the
// film's own resolution, 2x).
#pragma once
#include <string>
#include <vector>

#include "post/registration.h"
#include "renderer/image_io.h"
#include "study/region_scores.h"

namespace sweep::study {

struct ContactColumn {
  std::string camera;
  Image noisy, deconvolved;  // R, G, B
  double psnr = 0;           // frame PSNR of the deconvolution
  post::Shift crop_shift;    // where the crop object appears in this camera's deconvolution
  const Image* truth = nullptr;  // the error row's reference (null: the sheet's truth)
};

// `crop` null: no crop row.
void write_contact_sheet(const std::string& path, const Image& truth, const std::vector<ContactColumn>& columns,
                         const Region* crop);

}  // namespace sweep::study
