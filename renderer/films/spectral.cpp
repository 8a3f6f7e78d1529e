// Film "spectral": the mean spectral radiance of each pixel in N wavelength buckets, written to EXR
// in the OpenEXR layout for spectral images of Fichet, Pacanowski and Wilkie (JCGT 10(3), 2021),
// as pbrt-v4's spectral film writes it, plus R, G, B for viewers.
//
//   {"film": {"type": "spectral", "buckets": 16}}                  16 equal buckets over 360-830 nm
//   {"film": {"type": "spectral", "wavelengths": [400, 500, 600, 700]}}   3 buckets, edges given
//
// Keys (besides the shared film keys: resolution, filter, color_space, pixel_type):
//   buckets      integer in [1, 4700] (default 16): equal-width buckets over [360, 830] nm.
//   wavelengths  the bucket *edges* in nm (N + 1 numbers for N buckets), strictly increasing (by
//                0.001 nm at least), within [360, 830]; they need not be equal steps nor cover
//                the whole range (light outside the edges is in no bucket, and still in R, G, B).
//                Not with `buckets`.
//
// Channels: R, G, B, exactly what the `rgb` film computes from the same samples (XyzSum in
// renderer/base/film.h), then one channel per bucket named by the layout: "S0." (emissive,
// unpolarised Stokes component 0), the bucket's centre in nm with six decimals and a comma as the
// decimal mark (OpenEXR reads the last '.' of a name as a layer separator), and "nm", e.g.
// "S0.552,500000nm". Centres are all of three digits (360-830 nm), so OpenEXR's and OpenImageIO's
// name-sorted channel order is wavelength order. Header attributes: spectralLayoutVersion "1.0"
// and emissiveUnits "W.m^-2.sr^-1" (the layout's spelling for spectral radiance; pbrt-v4 writes the
// same). A bucket's value is a spectral radiance density: per nm, averaged over the bucket, on
// Sweep's relative radiance scale (emitters are normalised to luminance, not to watts), so the
// unit names the quantity, not an absolute calibration. Pixel type float32 unless
// `pixel_type: half`.
//
// Estimator. A camera sample carries four wavelengths λᵢ = P⁻¹((u + i/4) mod 1), u uniform, P the
// CDF of the visible density p (renderer/spectrum.h, SampledWavelengths::sample_visible): each λᵢ on
// its own has density p, and w.pdf[i] = p(λᵢ). The sample's estimate of bucket b = [e_b, e_b+1),
// width Δ_b = e_b+1 − e_b (the last bucket includes its upper edge), is
//
//   F_b = Σᵢ L(λᵢ) / w.pdf[i] · [λᵢ ∈ b] / (4 Δ_b),
//
// and the pixel value is the filter-weighted mean of F_b over its samples (renderer/base/film.h;
// dropped samples count as 0, as in R, G, B). Unbiased: E[L(λᵢ)/p(λᵢ) · [λᵢ ∈ b]] = ∫_b p(λ) L(λ)/p(λ) dλ = ∫_b L dλ for each i, so
// E[F_b] = 4 ∫_b L dλ / (4 Δ_b) = (1/Δ_b) ∫_b L(λ) dλ, the bucket's mean spectral radiance. When a
// dispersive refraction makes the path valid for the hero wavelength alone, the integrator calls
// terminate_secondary(): w.pdf[1..3] = 0 (those terms are skipped, their radiance is 0) and
// w.pdf[0] = p(λ₀)/4, so F_b = L(λ₀)/p(λ₀) · [λ₀ ∈ b] / Δ_b, whose expectation is the same
// (1/Δ_b) ∫_b L dλ because λ₀ alone has density p. The four wavelengths go to their own buckets
// (one sample may add to up to four buckets), and every bucket divides by the same spp, not by the
// number of wavelengths that happened to land in it (which would be a ratio estimator, biased).
#include <algorithm>
#include <cstdio>

#include "renderer/base/film.h"
#include "renderer/scene.h"

namespace sweep {
namespace {

class SpectralFilm;

class SpectralAccumulator final : public PixelAccumulator {
 public:
  SpectralAccumulator(const SpectralFilm& film, int spp, int n_aov);
  void reset_spectrum() override { std::fill(bucket_sum.begin(), bucket_sum.end(), 0.0); }
  void add_spectrum(const SampledSpectrum& L, const SampledWavelengths& w, float weight) override;
  const SpectralFilm& film;
  std::vector<double> bucket_sum;  // Σ L(λᵢ)/pdf(λᵢ) of the wavelengths in the bucket
};

class SpectralFilm final : public Film {
 public:
  SpectralFilm(const FilmSettings& s, std::vector<double> edges) : Film(s), edges_(std::move(edges)) {
    const int n = buckets();
    scale_.resize(n);
    for (int b = 0; b < n; ++b) scale_[b] = 1.0 / (kNumWavelengths * (edges_[b + 1] - edges_[b]));
  }
  std::string name() const override { return "spectral"; }
  int buckets() const { return int(edges_.size()) - 1; }
  // The bucket of λ, or −1 outside the edges.
  int bucket(float lambda) const {
    if (!(lambda >= edges_.front() && lambda <= edges_.back())) return -1;
    int b = int(std::upper_bound(edges_.begin(), edges_.end(), double(lambda)) - edges_.begin()) - 1;
    return std::min(b, buckets() - 1);
  }
  double centre(int b) const { return 0.5 * (edges_[b] + edges_[b + 1]); }
  std::vector<std::string> beauty_channels() const override {
    std::vector<std::string> ch = {"R", "G", "B"};
    for (int b = 0; b < buckets(); ++b) ch.push_back(channel_name(centre(b)));
    return ch;
  }
  static std::string channel_name(double nm) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "S0.%.6fnm", nm);
    std::string s = buf;
    s[s.rfind('.')] = ',';  // the decimal mark; "S0." keeps its dot
    return s;
  }
  std::unique_ptr<PixelAccumulator> make_accumulator(int spp, int n_aov) const override {
    return std::make_unique<SpectralAccumulator>(*this, spp, n_aov);
  }
  void write_pixel(int x, int y, const PixelAccumulator& a, Image& image) const override {
    const auto& acc = static_cast<const SpectralAccumulator&>(a);
    int next = 0;
    if (write_rgb(x, y, acc, image)) {
      const double inv = acc.inv_weight_sum();
      for (int b = 0; b < buckets(); ++b) image.at(x, y, 3 + b) = float(acc.bucket_sum[b] * scale_[b] * inv);
      next = 3 + buckets();
    }
    write_aovs(x, y, acc, next, image);
  }
  json metadata() const override { return {{"spectralLayoutVersion", "1.0"}, {"emissiveUnits", "W.m^-2.sr^-1"}}; }
  json describe() const override {
    json centres = json::array();
    for (int b = 0; b < buckets(); ++b) centres.push_back(centre(b));
    return {{"type", name()}, {"buckets", buckets()}, {"edges_nm", edges_}, {"centres_nm", centres}};
  }

 private:
  std::vector<double> edges_;  // N + 1 increasing edges in nm
  std::vector<double> scale_;  // 1 / (4 Δ_b)
};

SpectralAccumulator::SpectralAccumulator(const SpectralFilm& f, int spp, int n_aov)
    : PixelAccumulator(spp, n_aov, true), film(f), bucket_sum(size_t(f.buckets()), 0.0) {}

void SpectralAccumulator::add_spectrum(const SampledSpectrum& L, const SampledWavelengths& w, float weight) {
  for (int i = 0; i < kNumWavelengths; ++i) {
    if (w.pdf[i] == 0) continue;  // a terminated secondary wavelength
    int b = film.bucket(w.lambda[i]);
    if (b >= 0) bucket_sum[b] += double(weight) * (double(L[i]) / double(w.pdf[i]));
  }
}

std::unique_ptr<Film> make_spectral(Params& p, const FilmSettings& s) {
  std::vector<double> edges;
  if (p.has("wavelengths")) {
    if (p.has("buckets")) p.fail("buckets", "give either buckets or wavelengths (the bucket edges), not both");
    edges = p.get_numbers("wavelengths");
    if (edges.size() < 2) p.fail("wavelengths", "expected the bucket edges in nm (N + 1 numbers for N buckets): at least two");
    if (edges.size() > 4701) p.fail("wavelengths", "at most 4700 buckets (4701 edges), as for buckets");
    for (size_t i = 0; i < edges.size(); ++i) {
      const std::string at = "wavelengths[" + std::to_string(i) + "]";
      if (edges[i] < kLambdaMin || edges[i] > kLambdaMax)
        p.fail(at, "edge " + json(edges[i]).dump() + " nm outside the rendered range 360-830 nm");
      // 0.001 nm apart at least, so that no two bucket centres share a channel name (six decimals).
      if (i > 0 && !(edges[i] >= edges[i - 1] + 1e-3))
        p.fail(at, "bucket edges must be strictly increasing (" + json(edges[i]).dump() + " nm after " +
                       json(edges[i - 1]).dump() + " nm), at least 0.001 nm apart");
    }
  } else {
    const int n = p.get_int("buckets", 16, Range::between(1, 4700));
    for (int b = 0; b <= n; ++b) edges.push_back(kLambdaMin + (double(kLambdaMax) - kLambdaMin) * b / n);
  }
  // (The image's total size, buckets and AOVs included, is checked by the scene loader.)
  return std::make_unique<SpectralFilm>(s, std::move(edges));
}

FilmRegistry::Registration reg("spectral", make_spectral);

}  // namespace
}  // namespace sweep
