// BSDFs. A material is evaluated in the local shading frame (z = shading normal) and may change the
// sampled wavelengths (a dispersive interface terminates the secondary ones). Materials are plugins
// (renderer/materials/*.cpp), registered by the "type" a scene file names.
#pragma once
#include <memory>
#include <optional>

#include "renderer/params.h"
#include "renderer/registry.h"
#include "renderer/spectrum.h"
#include "renderer/base/texture.h"

namespace sweep {

struct BsdfSample {
  SampledSpectrum f;   // BSDF value (not times cosine)
  Vec3 wi;             // local frame
  float pdf = 0;       // solid-angle density; for a delta lobe the discrete probability
  bool delta = false;  // a specular event: no light sampling, no MIS
  // For a refraction, the relative index η_t/η_i the path crossed (f then carries 1/η²); the
  // integrator multiplies it back out for Russian roulette only. 1 for everything else.
  float eta = 1;
  // The ray went straight on, unchanged (a cut-out's hole): not a scattering vertex. The integrator
  // continues the ray and keeps the last real vertex for MIS; it does not count as a bounce.
  bool pass_through = false;
};

class Material {
 public:
  virtual ~Material() = default;
  // f(wo, wi), both directions in the local frame pointing away from the surface.
  virtual SampledSpectrum eval(const TextureContext& tc, Vec3 wo, Vec3 wi, const SampledWavelengths& w) const = 0;
  virtual float pdf(const TextureContext& tc, Vec3 wo, Vec3 wi, const SampledWavelengths& w) const = 0;
  virtual std::optional<BsdfSample> sample(const TextureContext& tc, Vec3 wo, float uc, Vec2 u,
                                           SampledWavelengths& w) const = 0;
  // False if sample() ignores its `uc` (a single lobe): the integrator then skips drawing it,
  // which keeps every other sample dimension unchanged.
  virtual bool uses_lobe_choice() const { return true; }
  // True if every lobe is a delta: light sampling is then skipped at this vertex.
  virtual bool is_delta() const { return false; }
  // The fraction of light that a straight line carries through the surface here unchanged (the
  // holes of a cut-out): shadow rays cross such surfaces weighted by it. 0 for an opaque surface;
  // may_pass_through() says whether it can ever be more, so scenes without cut-outs keep the
  // plain occlusion test.
  virtual float pass_through(const TextureContext& tc, const SampledWavelengths& w) const { return 0; }
  virtual bool may_pass_through() const { return false; }
  // An unlit surface (materials/unlit.cpp) shows unlit_radiance() and ends the path: no lighting,
  // no scattering.
  virtual bool is_unlit() const { return false; }
  virtual SampledSpectrum unlit_radiance(const TextureContext& tc, const SampledWavelengths& w) const { return SampledSpectrum(0.f); }
  // The albedo-like colour shown by the AOV pass (a rough reflectance).
  virtual SampledSpectrum albedo(const TextureContext& tc, const SampledWavelengths& w) const { return SampledSpectrum(0.f); }
};
using MaterialPtr = std::shared_ptr<const Material>;
using MaterialRegistry = Registry<Material, Params&>;

MaterialPtr make_material(Params& p);

struct Ggx;
// A microfacet lobe's roughness as scene files give it: "roughness" α (isotropic, default
// `default_roughness`) or "alpha_x" and "alpha_y", never both; every value within `r`.
Ggx parse_ggx_roughness(Params& p, double default_roughness, Range r);

}  // namespace sweep
