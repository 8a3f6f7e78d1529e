#include "cli/post_options.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "renderer/error.h"

namespace sweep::post {
namespace fs = std::filesystem;

static std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

static std::string number_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

Image read_input_image(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, expected an image");
  Image img;
  try {
    img = read_image(path);
  } catch (const InputError& e) {
    throw InputError(one_line(e.what()));
  }
  // One NaN would spread through every FFT-based result (convolve, deconvolve, registration).
  if (std::string bad = first_nonfinite_pixel(img); !bad.empty()) throw InputError(path + ": " + bad);
  return img;
}

double require_finite_nonnegative(double v, const std::string& flag) {
  if (!std::isfinite(v) || v < 0) throw InputError(flag + ": expected a finite number >= 0, got " + number_text(v));
  return v;
}

double require_finite_positive(double v, const std::string& flag) {
  if (!std::isfinite(v) || v <= 0) throw InputError(flag + ": expected a finite number > 0, got " + number_text(v));
  return v;
}


}  // namespace sweep::post
