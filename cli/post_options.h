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

// A result must be as finite as the inputs were: values that are each finite (3e38, a noise sigma
// of 1e300) can overflow float arithmetic together, and a NaN or infinite image would be refused
// as an input by the next command. Throws an InputError naming `path` and the first bad pixel.
void require_finite_result(const Image& img, const std::string& path);

// (Output folders: sweep::require_output_directory in renderer/image_io.h.)

}  // namespace sweep::post
