// Films turn a pixel's camera samples into the values written to the image. They are plugins
// (renderer/films/*.cpp) registered by the scene's `film.type`; the keys every film shares
// (resolution, filter, color_space, pixel_type) are FilmSettings, read by the scene loader.
//
// Accumulation is per pixel and deterministic: the render loop gives each worker its own
// PixelAccumulator, and each pixel is accumulated by exactly one worker, its samples in sample
// order, then written once with write_pixel(). No pixel is shared between workers and no sum
// depends on the thread count, so images are bit-identical for any number of threads.
//
// The film also averages the integrator's AOV channels (the same way for every film), and writes
// them after its own channels.
//
// The pixel estimate is a weighted mean, Σ wᵢ Lᵢ / Σ wᵢ over the pixel's samples, wᵢ the filter
// weight f/p of sample i's offset (renderer/pixel_filter.h): pbrt-v4's choice. Against the plain
// mean Σ wᵢ Lᵢ / spp (unbiased, E[w] = 1) it is consistent rather than unbiased (a bias O(1/spp)),
// but it returns a uniform region's radiance exactly whatever the weights, so a tabulated or
// negative-lobed filter adds no noise to flat areas, and the directly seen light is its own RGB.
// For box and tent every weight is 1 and it is the plain mean, bit for bit. A dropped sample (no
// camera ray, non-finite radiance) adds its weight and no radiance. AOVs are averaged with the
// same weights. With negative lobes Σ wᵢ can in principle be 0 at very low spp: the pixel is then
// written as 0.
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "renderer/color.h"
#include "renderer/image_io.h"
#include "renderer/params.h"
#include "renderer/registry.h"
#include "renderer/spectrum.h"

namespace sweep {

struct FilmSettings;
class Integrator;

// The CIE XYZ sum of a pixel's samples, and its mean in the output colour space: what the `rgb`
// film writes and what every film writes as R, G, B (so viewers show the same image).
struct XyzSum {
  double sum[3] = {0, 0, 0};
  void reset() { sum[0] = sum[1] = sum[2] = 0; }
  void add(const SampledSpectrum& L, const SampledWavelengths& w, double weight) {
    Vec3 xyz = to_xyz(L, w);
    sum[0] += weight * xyz.x;
    sum[1] += weight * xyz.y;
    sum[2] += weight * xyz.z;
  }
  // `inv`: 1 / Σ weights (PixelAccumulator::inv_weight_sum).
  Vec3 mean_rgb(ColorSpace cs, double inv) const {
    return xyz_to_rgb(cs, {float(sum[0] * inv), float(sum[1] * inv), float(sum[2] * inv)});
  }
};

// The weighted sum of one pixel's samples and the sum of their weights. One per worker, reset()
// before each pixel.
class PixelAccumulator {
 public:
  // `spectral`: the film also wants every sample's spectrum (add_spectrum); the rgb film does not,
  // so its per-sample work is the inline XYZ sum alone, no virtual call (the hot path).
  PixelAccumulator(int spp, int n_aov, bool spectral = false)
      : spp_(spp), spectral_(spectral), aov_sum_(size_t(n_aov), 0.0) {}
  virtual ~PixelAccumulator() = default;
  // Starts a new pixel.
  void reset() {
    xyz.reset();
    weight_sum_ = aov_weight_sum_ = 0;
    std::fill(aov_sum_.begin(), aov_sum_.end(), 0.0);
    if (spectral_) reset_spectrum();
  }
  // One finite radiance sample at the wavelengths the integrator left in `w` (a dispersive path
  // has pdf 0 at its terminated secondary wavelengths). A sample the render loop drops (no camera
  // ray, or non-finite radiance) is simply not added: it still counts in the mean (of spp samples),
  // so it darkens the pixel rather than brightening it.
  // `weight`: the sample's filter weight.
  void add(const SampledSpectrum& L, const SampledWavelengths& w, float weight) {
    weight_sum_ += weight;
    xyz.add(L, w, weight);
    if (spectral_) add_spectrum(L, w, weight);
  }
  // A sample the render loop drops: its weight counts, its radiance is 0 (and its AOVs, with
  // `aov_weight`: 0 for an aimed sample of lens-time weight 0, which is no sample at all there).
  void add_dropped(float weight) { add_dropped(weight, weight); }
  void add_dropped(float weight, float aov_weight) {
    weight_sum_ += weight;
    aov_weight_sum_ += aov_weight;
  }
  // The integrator's AOV values of the same sample (non-finite values count as 0), after add().
  // `weight`: the filter weight times the camera's lens-time weight (CameraRay::lens_time_weight).
  // AOVs are normalised by the sum of these weights, so an AOV that is constant over the pixel
  // (an object label, a depth) stays exactly that constant under weighted lens-time samples.
  void add_aov(std::span<const float> aov, float weight) {
    const double wd = weight;
    aov_weight_sum_ += wd;
    for (size_t k = 0; k < aov_sum_.size(); ++k) aov_sum_[k] += wd * (std::isfinite(aov[k]) ? aov[k] : 0.f);
  }
  int spp() const { return spp_; }
  double weight_sum() const { return weight_sum_; }
  // What the sums are multiplied by to give the pixel: 1 / Σ weights, 0 when that is 0.
  double inv_weight_sum() const { return weight_sum_ != 0 ? 1.0 / weight_sum_ : 0.0; }
  const std::vector<double>& aov_sum() const { return aov_sum_; }
  double inv_aov_weight_sum() const { return aov_weight_sum_ != 0 ? 1.0 / aov_weight_sum_ : 0.0; }
  XyzSum xyz;  // every film writes R, G, B from it

 protected:
  virtual void reset_spectrum() {}
  virtual void add_spectrum(const SampledSpectrum& L, const SampledWavelengths& w, float weight) {}

 private:
  int spp_;
  double weight_sum_ = 0, aov_weight_sum_ = 0;
  bool spectral_;
  std::vector<double> aov_sum_;
};

class Film {
 public:
  explicit Film(const FilmSettings& settings);
  virtual ~Film() = default;
  virtual std::string name() const = 0;
  // The film's own channels ("R", "G", "B", ...), written when the integrator has a beauty pass.
  virtual std::vector<std::string> beauty_channels() const = 0;
  // A render's image channels: the beauty channels (if the integrator has a beauty pass), then
  // the integrator's AOV channels.
  std::vector<std::string> channels(const Integrator& integ) const;
  // One per worker, for a render of `spp` samples a pixel and `n_aov` AOV channels.
  virtual std::unique_ptr<PixelAccumulator> make_accumulator(int spp, int n_aov) const = 0;
  // Writes the mean of the accumulated pixel into `image` at (x, y): the beauty channels first
  // when the image has them (image.nchannels() > n_aov), then the AOVs.
  virtual void write_pixel(int x, int y, const PixelAccumulator& acc, Image& image) const = 0;
  // EXR header attributes the film's output needs (e.g. the spectral layout's), merged into the
  // render's metadata.
  virtual json metadata() const { return json::object(); }
  // The film as `sweep info` and the `sweep:scene` header report it.
  virtual json describe() const { return {{"type", name()}}; }

 protected:
  // The AOV means, written from channel `first` on.
  static void write_aovs(int x, int y, const PixelAccumulator& acc, int first, Image& image);
  // R, G, B (channels 0-2) from the accumulator's XYZ sum when the image has a beauty pass
  // (image.nchannels() > n_aov); true if it wrote them.
  bool write_rgb(int x, int y, const PixelAccumulator& acc, Image& image) const;
  ColorSpace color_space_;
};

// Factories read their own keys from the scene's `film` object (after the shared ones).
using FilmRegistry = Registry<Film, Params&, const FilmSettings&>;
std::unique_ptr<Film> make_film(Params& p, const FilmSettings& settings);

}  // namespace sweep
