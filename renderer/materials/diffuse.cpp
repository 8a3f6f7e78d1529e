// Material "diffuse": Lambertian reflection.
//   {"type": "diffuse", "reflectance": <albedo spectrum, default 0.5>}
// f = R/π; sampled by the cosine-weighted hemisphere (pdf cosθ/π, so the weight f·cos/pdf = R).
#include "renderer/base/material.h"
#include "renderer/sampling.h"

namespace sweep {
namespace {

class Diffuse final : public Material {
 public:
  explicit Diffuse(TexturePtr r) : r_(std::move(r)) {}
  SampledSpectrum eval(const TextureContext& tc, Vec3 wo, Vec3 wi, const SampledWavelengths& w) const override {
    if (wo.z * wi.z <= 0) return SampledSpectrum(0.f);
    return r_->at(tc, w) * kInvPi;
  }
  float pdf(const TextureContext&, Vec3 wo, Vec3 wi, const SampledWavelengths&) const override {
    return wo.z * wi.z > 0 ? std::abs(wi.z) * kInvPi : 0.f;
  }
  std::optional<BsdfSample> sample(const TextureContext& tc, Vec3 wo, float, Vec2 u, SampledWavelengths& w) const override {
    Vec3 wi = sample_cosine_hemisphere(u);
    if (wo.z < 0) wi.z = -wi.z;  // reflect on the side the light came from (two-sided)
    if (wi.z == 0) return std::nullopt;
    return BsdfSample{r_->at(tc, w) * kInvPi, wi, std::abs(wi.z) * kInvPi, false};
  }
  bool uses_lobe_choice() const override { return false; }
  SampledSpectrum albedo(const TextureContext& tc, const SampledWavelengths& w) const override { return r_->evaluate(tc, w); }

 private:
  TexturePtr r_;
};

MaterialRegistry::Registration reg("diffuse", [](Params& p) -> std::unique_ptr<Material> {
  TexturePtr r = p.has("reflectance") ? parse_spectrum_texture(p, "reflectance", SpectrumKind::Albedo)
                                      : make_constant_texture(make_constant_spectrum(0.5f));
  return std::make_unique<Diffuse>(r);
});

}  // namespace
}  // namespace sweep
