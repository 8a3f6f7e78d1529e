// A parallel loop over the bins of a half spectrum: every pointwise filter (Wiener, convolution,
// phase ramps, cross-power) is one of these, split over rows with oneTBB.
#pragma once
#include <cmath>

#include <tbb/parallel_for.h>

#include "post/fft.h"

namespace sweep::post {

// fn(kx, ky, bin) for every bin of s.
template <class Fn>
void for_each_bin(Spectrum& s, Fn&& fn) {
  const int cols = s.cols();
  tbb::parallel_for(0, s.height, [&](int ky) {
    for (int kx = 0; kx < cols; ++kx) fn(kx, ky, s.at(kx, ky));
  });
}

// Frequency of bin (kx, ky) in cycles per pixel.
inline double bin_frequency(const Spectrum& s, int kx, int ky) {
  double fx = double(kx) / s.width, fy = double(signed_row_frequency(ky, s.height)) / s.height;
  return std::sqrt(fx * fx + fy * fy);
}

}  // namespace sweep::post
