// The tables generated at build time by renderer/tools/spectral_tables_gen.cpp.
#pragma once

namespace sweep {
extern const int kRgb2SpecRes;
// The CIE 1931 2° colour-matching functions at 360..830 nm in 1 nm steps: colord-data's 5 nm table
// Sprague-interpolated (renderer/sprague.h), so kCieX[5 i] is the 5 nm table's value i.
constexpr int kCieSamples = 471;
extern const float kCieX[kCieSamples], kCieY[kCieSamples], kCieZ[kCieSamples];
// D65 at 360..830 nm in 5 nm steps, 1 at 560 nm (the CIE interpolates D65 linearly; so do we).
extern const float kCieD65[95];
extern const float kRgb2SpecScale[];
extern const float kRgb2SpecData[];  // [3][res][res][res][3]
}  // namespace sweep
