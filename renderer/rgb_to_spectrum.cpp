#include "renderer/rgb_to_spectrum.h"

#include <algorithm>

#include "renderer/spectral_tables.h"

namespace sweep {

float SigmoidPolynomial::max_value() const {
  // The quadratic's extremes on [0,1] are at the ends or its vertex.
  float r = std::max((*this)(360.f), (*this)(830.f));
  if (c0 != 0) {
    float t = -c1 / (2 * c0);
    if (t > 0 && t < 1) r = std::max(r, (*this)(360.f + 470.f * t));
  }
  return r;
}

SigmoidPolynomial rgb_to_sigmoid_table(Vec3 rgb) {
  float c[3] = {std::clamp(rgb.x, 0.f, 1.f), std::clamp(rgb.y, 0.f, 1.f), std::clamp(rgb.z, 0.f, 1.f)};
  if (c[0] == c[1] && c[1] == c[2]) {
    // Grey: a constant spectrum, S(c2) = v exactly.
    float v = c[0];
    if (v <= 0) return {0, 0, -std::numeric_limits<float>::infinity()};
    if (v >= 1) return {0, 0, std::numeric_limits<float>::infinity()};
    return {0, 0, (v - 0.5f) / std::sqrt(v * (1 - v))};
  }
  const int res = kRgb2SpecRes;
  int l = (c[0] >= c[1] && c[0] >= c[2]) ? 0 : (c[1] >= c[2] ? 1 : 2);
  float z = c[l];
  float x = c[(l + 1) % 3] * (res - 1) / z, y = c[(l + 2) % 3] * (res - 1) / z;
  int xi = std::min(int(x), res - 2), yi = std::min(int(y), res - 2);
  int zi = int(std::upper_bound(kRgb2SpecScale, kRgb2SpecScale + res, z) - kRgb2SpecScale) - 1;
  zi = std::clamp(zi, 0, res - 2);
  float dx = x - xi, dy = y - yi, dz = (z - kRgb2SpecScale[zi]) / (kRgb2SpecScale[zi + 1] - kRgb2SpecScale[zi]);
  float out[3];
  for (int k = 0; k < 3; ++k) {
    auto co = [&](int ddx, int ddy, int ddz) {
      return kRgb2SpecData[((((size_t(l) * res + zi + ddz) * res + yi + ddy) * res + xi + ddx) * 3) + k];
    };
    out[k] = lerp(dz, lerp(dy, lerp(dx, co(0, 0, 0), co(1, 0, 0)), lerp(dx, co(0, 1, 0), co(1, 1, 0))),
                  lerp(dy, lerp(dx, co(0, 0, 1), co(1, 0, 1)), lerp(dx, co(0, 1, 1), co(1, 1, 1))));
  }
  return {out[0], out[1], out[2]};
}

}  // namespace sweep
