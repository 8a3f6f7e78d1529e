// Material "conductor": a metal with a spectral complex index n + ik and exact conductor Fresnel,
// smooth (a delta mirror) or rough (GGX / Trowbridge-Reitz microfacets, height-correlated Smith
// masking, visible-normal sampling after Heitz 2018). Two-sided.
//   {"type": "conductor", "metal": "Au"}            bundled tables Au, Ag, Cu, Al (scenes/data/ior/)
//   {"type": "conductor", "ior_file": "my.txt"}     a "wavelength_nm n k" table
//   {"type": "conductor", "n": <spectrum>, "k": <spectrum>}
//   "roughness": α (default 0: smooth), or "alpha_x" and "alpha_y" for an anisotropic lobe
//   (along the shading frame's tangents). α < 0.001 is treated as smooth.
#include "renderer/ior.h"
#include "renderer/base/material.h"
#include "renderer/scattering.h"

namespace sweep {
namespace {

class Conductor final : public Material {
 public:
  Conductor(ConductorIor ior, Ggx ggx) : ior_(std::move(ior)), ggx_(ggx), smooth_(ggx.effectively_smooth()) {}

  bool is_delta() const override { return smooth_; }

  SampledSpectrum eval(const TextureContext&, Vec3 wo, Vec3 wi, const SampledWavelengths& w) const override {
    if (smooth_ || wo.z * wi.z <= 0) return SampledSpectrum(0.f);
    if (wo.z < 0) wo = -wo, wi = -wi;
    Vec3 wm = normalize(wo + wi);
    float c = ggx_.D(wm) * ggx_.G(wo, wi) / (4 * wo.z * wi.z);
    return fresnel(std::abs(dot(wo, wm)), w) * c;
  }

  float pdf(const TextureContext&, Vec3 wo, Vec3 wi, const SampledWavelengths&) const override {
    if (smooth_ || wo.z * wi.z <= 0) return 0;
    if (wo.z < 0) wo = -wo, wi = -wi;
    Vec3 wm = normalize(wo + wi);
    // Reflection maps the visible-normal density to directions with Jacobian 1 / (4 |wo·m|).
    return ggx_.D_visible(wo, wm) / (4 * std::abs(dot(wo, wm)));
  }

  bool uses_lobe_choice() const override { return false; }
  std::optional<BsdfSample> sample(const TextureContext& tc, Vec3 wo, float, Vec2 u, SampledWavelengths& w) const override {
    if (wo.z == 0) return std::nullopt;
    if (smooth_) {
      Vec3 wi = reflect_z(wo);
      return BsdfSample{fresnel(std::abs(wo.z), w) * (1 / std::abs(wo.z)), wi, 1.f, true};
    }
    const float flip = wo.z < 0 ? -1.f : 1.f;
    Vec3 wo_up = wo * flip;
    Vec3 wm = ggx_.sample_visible(wo_up, u);
    Vec3 wi_up = reflect(wo_up, wm);
    if (wi_up.z <= 0) return std::nullopt;  // reflected below the macro-surface: masked
    Vec3 wi = wi_up * flip;
    float p = pdf(tc, wo, wi, w);
    if (p == 0) return std::nullopt;
    return BsdfSample{eval(tc, wo, wi, w), wi, p, false};
  }

  // Normal-incidence reflectance.
  SampledSpectrum albedo(const TextureContext&, const SampledWavelengths& w) const override { return fresnel(1.f, w); }

 private:
  SampledSpectrum fresnel(float cos_i, const SampledWavelengths& w) const {
    SampledSpectrum n = ior_.n->sample(w), k = ior_.k->sample(w), F;
    for (int i = 0; i < kNumWavelengths; ++i) F[i] = fresnel_conductor(cos_i, n[i], k[i]);
    return F;
  }
  ConductorIor ior_;
  Ggx ggx_;
  bool smooth_;
};

MaterialRegistry::Registration reg("conductor", [](Params& p) -> std::unique_ptr<Material> {
  ConductorIor ior = parse_conductor_ior(p);
  Ggx ggx = parse_ggx_roughness(p, 0.0, Range::non_negative());
  // A smooth-but-not-quite lobe in one direction only would divide by zero in D.
  if (!ggx.effectively_smooth()) ggx.ax = std::max(ggx.ax, 1e-3f), ggx.ay = std::max(ggx.ay, 1e-3f);
  return std::make_unique<Conductor>(std::move(ior), ggx);
});

}  // namespace
}  // namespace sweep
