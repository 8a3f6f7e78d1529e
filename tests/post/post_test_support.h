// Shared helpers for the post-processing tests: synthetic images with a natural-image spectrum,
// small PSFs, temporary directories and running the `sweep` binary.
#pragma once
#include <filesystem>
#include <string>

#include "post/plane.h"

namespace sweep::post::test {

// A w x h image whose spectrum falls as 1/|f| (amplitude), like natural images, with random phases
// from `seed`, scaled to [0.1, 0.9] so that blur and noise stay inside [0, 1].
Plane natural_like_image(int w, int h, uint64_t seed);

// Unit-sum uniform disc of the given radius on a (2r+1)^2 grid, 4x4 supersampled per pixel.
Plane disc_psf(double radius);

// A fresh empty directory under the system temp dir, removed by the destructor.
struct TempDir {
  std::filesystem::path path;
  TempDir();
  ~TempDir();
  std::string file(const std::string& name) const { return (path / name).string(); }
};

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};
// Runs the `sweep` binary (SWEEP_BINARY) with the given argument string (shell-quoted by caller).
RunResult run_sweep(const std::string& args);

}  // namespace sweep::post::test
