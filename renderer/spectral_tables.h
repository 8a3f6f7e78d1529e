// The tables generated at build time by renderer/tools/spectral_tables_gen.cpp.
#pragma once

namespace sweep {
extern const int kRgb2SpecRes;
extern const float kCieX[95], kCieY[95], kCieZ[95], kCieD65[95];  // 360..830 nm, 5 nm steps
extern const float kRgb2SpecScale[];
extern const float kRgb2SpecData[];  // [3][res][res][res][3]
}  // namespace sweep
