// Input checks shared by the post-processing subcommands. Every failure is an InputError with a
// one-line message that names the file or the flag, raised before any output is written.
#pragma once
#include <string>

#include "renderer/image_io.h"

namespace sweep::post {

// read_image with a clear message for a missing file, and library messages folded onto one line.
Image read_input_image(const std::string& path);

// v must be a finite number >= 0 (CLI11 accepts "nan" and "inf" as numbers).
double require_finite_nonnegative(double v, const std::string& flag);
double require_finite_positive(double v, const std::string& flag);

// (Output folders: sweep::require_output_directory in renderer/image_io.h.)

}  // namespace sweep::post
