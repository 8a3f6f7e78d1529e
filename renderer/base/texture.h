// Spectral textures: what a material parameter evaluates to at a shading point. Constant spectra,
// and image and procedural textures as plugins (renderer/textures/*.cpp, one file each, registered
// by the "texture" name a scene file gives), so materials never need to know which.
#pragma once
#include <memory>

#include "renderer/params.h"
#include "renderer/registry.h"
#include "renderer/spectrum.h"

namespace sweep {

class SpectrumTexture;

struct TextureContext {
  TextureContext() = default;
  TextureContext(Vec3 p_, Vec2 uv_) : p(p_), uv(uv_) {}
  // A copy is a new context of the same point: it starts without a memo, so that a copy moved to
  // another point (a bump-mapping offset, say) cannot read the original's value.
  TextureContext(const TextureContext& o) : p(o.p), uv(o.uv) {}
  TextureContext& operator=(const TextureContext& o) {
    p = o.p;
    uv = o.uv;
    memo_texture = nullptr;
    return *this;
  }
  Vec3 p;
  Vec2 uv;
  // The last value SpectrumTexture::at() computed here. A material reads its texture in eval()
  // (light sampling) and again in sample() at the same point and wavelengths: the second read is
  // then a copy instead of a texture lookup and a spectrum evaluation. A context is one shading
  // point: for another point make a new context or a copy (changing p or uv in place would keep
  // the memo).
  mutable const SpectrumTexture* memo_texture = nullptr;
  mutable const SampledWavelengths* memo_w = nullptr;
  mutable std::array<float, kNumWavelengths> memo_lambda{};
  mutable SampledSpectrum memo;
};

class SpectrumTexture {
 public:
  virtual ~SpectrumTexture() = default;
  virtual SampledSpectrum evaluate(const TextureContext& ctx, const SampledWavelengths& w) const = 0;
  // evaluate(), remembered in the context for the next call with the same texture and wavelengths
  // (all four wavelengths are compared too: a caller may change w in place between calls).
  SampledSpectrum at(const TextureContext& ctx, const SampledWavelengths& w) const {
    if (ctx.memo_texture == this && ctx.memo_w == &w && ctx.memo_lambda == w.lambda) return ctx.memo;
    ctx.memo = evaluate(ctx, w);
    ctx.memo_texture = this;
    ctx.memo_w = &w;
    ctx.memo_lambda = w.lambda;
    return ctx.memo;
  }
  // An upper bound of the value over all points and wavelengths (for light powers, sanity checks).
  virtual float max_value() const = 0;
};
using TexturePtr = std::shared_ptr<const SpectrumTexture>;

enum class SpectrumKind { Albedo, Unbounded, Illuminant };

// Parses a spectrum value of a scene file:
//   number                 constant spectrum (for Illuminant: that times D65, Y-normalised)
//   [r, g, b]              linear sRGB, upsampled (Jakob-Hanika); an illuminant is then times D65
//   {"rgb": [r,g,b], "scale": s}
//   {"blackbody": kelvin, "scale": s}      Y-normalised Planck spectrum
//   {"d65": s}                             Y-normalised D65 times s
//   {"spectrum": [[nm, v], ...]}           piecewise linear
// Albedo values must lie in [0, 1].
SpectrumPtr parse_spectrum(Params& owner, const std::string& key, SpectrumKind kind);
// Any of the above (a constant texture), or {"texture": "<plugin>", ...} for a varying one
// ("image", "checker").
TexturePtr parse_spectrum_texture(Params& owner, const std::string& key, SpectrumKind kind);
TexturePtr make_constant_texture(SpectrumPtr s);

// Texture plugins: the factory gets the texture's own object and the kind of value it stands for.
using TextureRegistry = Registry<SpectrumTexture, Params&, SpectrumKind>;

}  // namespace sweep
