// Material "plastic": a Lambertian base under a smooth dielectric coating.
//   {"type": "plastic", "reflectance": <albedo texture, default 0.5>, "ior": 1.5}
// Light either reflects specularly off the coating (Fresnel F(θo), a delta lobe) or enters it,
// scatters diffusely any number of times between the base and the coating's underside, and
// leaves. Summing those inner bounces in closed form (Mitsuba's smooth plastic model) gives
//   f_d = (1 − F(θi)) (1 − F(θo)) R / (π η² (1 − R F̄ᵢ)),
// F̄ᵢ the coating's hemispherical reflectance seen from inside. Because ∫(1 − F) cos/π = η² (1 − F̄ᵢ)
// over the outer hemisphere, the albedo is F(θo) + (1 − F(θo)) R (1 − F̄ᵢ) / (1 − R F̄ᵢ) ≤ 1, and
// exactly 1 for R = 1: energy-conserving, and lossless for a white base. The coating's index is
// constant (no dispersion). The specular lobe is chosen with probability F(θo).
#include "renderer/base/material.h"
#include "renderer/sampling.h"
#include "renderer/scattering.h"

namespace sweep {
namespace {

// F̄ = ∫ F(cos θ) 2 cos θ sin θ dθ = ∫₀¹ F(√u) du, midpoint rule (F has a kink at the critical
// angle; 2¹⁶ points put the error far below 1e-5).
double hemispherical_fresnel(float eta) {
  const int n = 1 << 16;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += fresnel_dielectric(float(std::sqrt((i + 0.5) / n)), eta);
  return sum / n;
}

class Plastic final : public Material {
 public:
  Plastic(TexturePtr r, float eta) : r_(std::move(r)), eta_(eta), fdr_inside_(float(hemispherical_fresnel(1 / eta))) {}

  SampledSpectrum eval(const TextureContext& tc, Vec3 wo, Vec3 wi, const SampledWavelengths& w) const override {
    if (wo.z * wi.z <= 0) return SampledSpectrum(0.f);
    float Fo = fresnel_dielectric(std::abs(wo.z), eta_), Fi = fresnel_dielectric(std::abs(wi.z), eta_);
    SampledSpectrum R = r_->at(tc, w), f;
    for (int i = 0; i < kNumWavelengths; ++i)
      f[i] = (1 - Fo) * (1 - Fi) * R[i] / (kPi * eta_ * eta_ * (1 - R[i] * fdr_inside_));
    return f;
  }
  float pdf(const TextureContext&, Vec3 wo, Vec3 wi, const SampledWavelengths&) const override {
    if (wo.z * wi.z <= 0) return 0;
    return (1 - fresnel_dielectric(std::abs(wo.z), eta_)) * std::abs(wi.z) * kInvPi;
  }
  std::optional<BsdfSample> sample(const TextureContext& tc, Vec3 wo, float uc, Vec2 u, SampledWavelengths& w) const override {
    if (wo.z == 0) return std::nullopt;
    float Fo = fresnel_dielectric(std::abs(wo.z), eta_);
    if (uc < Fo) return BsdfSample{SampledSpectrum(Fo / std::abs(wo.z)), reflect_z(wo), Fo, true};
    Vec3 wi = sample_cosine_hemisphere(u);
    if (wo.z < 0) wi.z = -wi.z;
    if (wi.z == 0) return std::nullopt;
    return BsdfSample{eval(tc, wo, wi, w), wi, (1 - Fo) * std::abs(wi.z) * kInvPi, false};
  }
  SampledSpectrum albedo(const TextureContext& tc, const SampledWavelengths& w) const override { return r_->evaluate(tc, w); }

 private:
  TexturePtr r_;
  float eta_, fdr_inside_;
};

MaterialRegistry::Registration reg("plastic", [](Params& p) -> std::unique_ptr<Material> {
  TexturePtr r = p.has("reflectance") ? parse_spectrum_texture(p, "reflectance", SpectrumKind::Albedo)
                                      : make_constant_texture(make_constant_spectrum(0.5f));
  float eta = p.get_float("ior", 1.5, Range::positive());
  return std::make_unique<Plastic>(r, eta);
});

}  // namespace
}  // namespace sweep
