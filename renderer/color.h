// Output colour spaces. Film accumulates CIE XYZ; these map XYZ (D65-relative, Y = 1 for the
// reference white) to the linear RGB written to EXR.
#pragma once
#include <string>

#include "renderer/math.h"

namespace sweep {

enum class ColorSpace { LinearSrgb, AcesCg, Xyz };

ColorSpace parse_color_space(const std::string& name);  // "srgb" | "acescg" | "xyz"
std::string color_space_name(ColorSpace cs);
// EXR "chromaticities" for the space: {rx, ry, gx, gy, bx, by, wx, wy}.
std::array<float, 8> color_space_chromaticities(ColorSpace cs);
Vec3 xyz_to_rgb(ColorSpace cs, Vec3 xyz);
Vec3 srgb_to_xyz(Vec3 rgb);

}  // namespace sweep
