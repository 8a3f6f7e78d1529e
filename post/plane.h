// One image channel as a dense float plane, the unit every post-processing stage works on:
// deconvolution, convolution, registration and metrics all run channel by channel.
#pragma once
#include <cstddef>
#include <vector>

namespace sweep::post {

struct Plane {
  int width = 0, height = 0;
  std::vector<float> px;  // row-major, top row first

  Plane() = default;
  Plane(int w, int h, float fill = 0.f) : width(w), height(h), px(size_t(w) * h, fill) {}
  Plane(int w, int h, std::vector<float> values) : width(w), height(h), px(std::move(values)) {}
  size_t size() const { return px.size(); }
  float& at(int x, int y) { return px[size_t(y) * width + x]; }
  float at(int x, int y) const { return px[size_t(y) * width + x]; }
};

}  // namespace sweep::post
