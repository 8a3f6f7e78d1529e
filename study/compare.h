// The camera comparison of the paper's Sec. 5 (Fig. 8-10), ray traced: `sweep compare` and any
// program that links the library run it the same way.
//
// For a scene whose camera is a focus sweep, each named camera (study/compare_scenes.h: a bokeh,
// or "normal", a static thin lens) renders the scene; a pinhole renders the sharp ground truth
// with every object frozen at t = 0. Each render is the mean of two renders at spp/2 with seeds
// seed and seed + 1, whose difference measures its Monte Carlo noise. Then, per camera:
//   1. the deconvolution PSF: the analytic centre PSF (s = 0, m = 0) for a focus sweep, the focus
//      object's PSF at rest for the normal camera; checked against a rendered point source;
//   2. sensor noise (Gaussian sigma, optional Poisson) with a fixed seed on the image as the
//      sensor records it (the clipped bowl's is eta times darker), then exposure normalisation by
//      1/eta;
//   3. Wiener deconvolution, power-law prior, noise level sqrt(sigma^2 + photon + MC variance)/eta,
//      taper boundary (post/boundary.h);
//   4. PSNR and SSIM over the frame and per object (study/region_scores.h) against the ground
//      truth where the camera's deconvolution puts each object: for a focus sweep a second pinhole
//      render with every object frozen at its in-focus time s/w (m·s/w px from t = 0), for the
//      normal camera the t = 0 one; `register_shifts` also aligns each region by the residual shift
//      that minimises its MSE.
// Outputs in OUTDIR (docs/compare.md): metrics.csv, summary.json, blurred_/noisy_/deconvolved_/
// psf_<camera>.exr, ground_truth.exr, ground_truth_in_focus.exr, contact.png. Renders already in OUTDIR whose header key
// (scene hash, spp, seed) matches are reused.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "renderer/scene.h"

namespace sweep::study {

struct CompareOptions {
  std::vector<std::string> cameras = {"normal", "disc", "bowl", "clipped_bowl"};
  int spp = 0;                       // 0: the scene's; must be even (two seeds of spp/2)
  std::optional<uint64_t> seed;      // unset: the scene's
  double noise_sigma = 1e-3;         // Gaussian sensor noise, [0, 1] units
  std::optional<double> poisson_photons;
  uint64_t noise_seed = 1;
  std::optional<std::string> focus_object;  // the normal camera's focus; unset: the sweep centre
  bool register_shifts = false;
  int crop = 16;                     // border px left out of every score
  int threads = 0;
  bool psf_check = true;
  int psf_check_spp = 1024;
  double psf_check_source_px = 6;   // diameter of the check's emitting disc in the image
  bool contact_sheet = true;
  std::function<void(const std::string&)> progress;  // one line per stage
};

struct CompareRow {
  std::string camera, region;
  double psnr = 0, ssim = 0, shift_x = 0, shift_y = 0;
};

struct CompareResult {
  std::vector<CompareRow> rows;  // metrics.csv: the deconvolved images' scores
  json summary;                  // summary.json
};

// Everything is validated (InputError, one line) before OUTDIR is created or anything written.
CompareResult run_compare(const std::string& scene_file, const std::vector<std::string>& overrides,
                          const std::string& outdir, const CompareOptions& opts);
// The same for a scene given as JSON; `file_for_messages` names it and is where relative paths
// (textures, meshes) resolve, as for load_scene_json.
CompareResult run_compare_json(json scene, const std::string& file_for_messages, const std::vector<std::string>& overrides,
                               const std::string& outdir, const CompareOptions& opts);

}  // namespace sweep::study
