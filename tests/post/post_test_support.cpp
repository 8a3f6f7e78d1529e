#include "post_test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "post/fft.h"
#include "renderer/sampler.h"

namespace sweep::post::test {
namespace fs = std::filesystem;

Plane natural_like_image(int w, int h, uint64_t seed) {
  Spectrum s = forward_fft(Plane(w, h));
  Pcg32 rng(seed);
  for (int ky = 0; ky < h; ++ky)
    for (int kx = 0; kx < s.cols(); ++kx) {
      double fx = double(kx) / w, fy = double(signed_row_frequency(ky, h)) / h;
      double f = std::sqrt(fx * fx + fy * fy);
      if (f == 0) continue;
      double phase = 2 * std::numbers::pi * rng.next_double();
      s.at(kx, ky) = std::polar(float(1.0 / f), float(phase));
    }
  Plane p = inverse_fft(s);
  auto [lo, hi] = std::minmax_element(p.px.begin(), p.px.end());
  float a = *lo, b = *hi;
  for (float& v : p.px) v = 0.1f + 0.8f * (v - a) / (b - a);
  return p;
}

Plane disc_psf(double radius) {
  int r = int(std::ceil(radius));
  Plane p(2 * r + 1, 2 * r + 1);
  double sum = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      int inside = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          double dx = x - r + (sx + 0.5) / 4 - 0.5, dy = y - r + (sy + 0.5) / 4 - 0.5;
          inside += dx * dx + dy * dy <= radius * radius;
        }
      p.at(x, y) = float(inside);
      sum += inside;
    }
  for (float& v : p.px) v = float(v / sum);
  return p;
}

TempDir::TempDir() {
  static int counter = 0;
  path = fs::temp_directory_path() / ("sweep_post_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(path);
  fs::create_directories(path);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path, ec);
}

static std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RunResult run_sweep(const std::string& args) {
  TempDir t;
  std::string cmd = std::string("'") + SWEEP_BINARY + "' " + args + " >'" + t.file("out") + "' 2>'" + t.file("err") + "'";
  int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(t.file("out"));
  r.err = slurp(t.file("err"));
  return r;
}

}  // namespace sweep::post::test
