#include "renderer/base/texture.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace sweep {
namespace {

class ConstantTexture final : public SpectrumTexture {
 public:
  explicit ConstantTexture(SpectrumPtr s) : s_(std::move(s)) {}
  SampledSpectrum evaluate(const TextureContext&, const SampledWavelengths& w) const override { return s_->sample(w); }
  float max_value() const override { return s_->max_value(); }
 private:
  SpectrumPtr s_;
};

Vec3 rgb_from(const json& v, Params& owner, const std::string& key) {
  if (!v.is_array() || v.size() != 3) owner.fail(key, "expected [r, g, b]");
  Vec3 c;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) owner.fail(key, "expected [r, g, b] numbers");
    c[i] = v[i].get<float>();
    if (!std::isfinite(c[i]) || c[i] < 0) owner.fail(key, "colour components must be finite and >= 0");
  }
  return c;
}

// Every spectrum a scene gives (a colour, an emitter's radiance) at most this: each value fitting a
// float is not enough, since an RGB times its "scale" can overflow (1e30 × 1e30 reached the
// RGB-to-spectrum lookup as inf and crashed it), an emitter's 2·max scaling can (3e38 became
// NaN samples, silently dropped), and the film's float sums of spp × radiance × throughput overflow
// long before 3e38. 1e20 is far above any light a scene needs.
constexpr float kMaxSpectrumValue = 1e20f;

void check_magnitude(float m, Params& p, const std::string& key) {
  if (m <= kMaxSpectrumValue) return;
  char got[32];
  std::snprintf(got, sizeof got, "%g", double(m));
  p.fail(key, std::string("values up to 1e20 (the film's float sums overflow beyond); got ") + got);
}

}  // namespace

TexturePtr make_constant_texture(SpectrumPtr s) { return std::make_shared<ConstantTexture>(std::move(s)); }

SpectrumPtr parse_spectrum(Params& owner, const std::string& key, SpectrumKind kind) {
  const json& v = owner.get_json(key);
  auto check_albedo = [&](Vec3 c) {
    if (kind == SpectrumKind::Albedo && (c.x > 1 || c.y > 1 || c.z > 1))
      owner.fail(key, "a reflectance must lie in [0, 1]");
  };
  auto from_rgb = [&](Vec3 c, RgbUpsampling mode = RgbUpsampling::Exact) {
    check_albedo(c);
    check_magnitude(std::max({c.x, c.y, c.z}), owner, key);
    switch (kind) {
      case SpectrumKind::Albedo: return make_rgb_albedo(c, mode);
      case SpectrumKind::Unbounded: return make_rgb_unbounded(c, mode);
      default: return make_rgb_illuminant(c, mode);
    }
  };
  if (v.is_number()) {
    float c = v.get<float>();
    if (!std::isfinite(c) || c < 0) owner.fail(key, "must be finite and >= 0");
    check_albedo({c, c, c});
    check_magnitude(c, owner, key);
    return kind == SpectrumKind::Illuminant ? make_d65(c) : make_constant_spectrum(c);
  }
  if (v.is_array()) return from_rgb(rgb_from(v, owner, key));
  if (!v.is_object()) owner.fail(key, "expected a number, [r, g, b] or a spectrum object");
  Params p(v, owner.file(), owner.path_of(key));
  SpectrumPtr s;
  if (p.has("rgb")) {
    Vec3 c = rgb_from(p.get_json("rgb"), p, "rgb") * p.get_float("scale", 1.0, Range::non_negative());
    // "exact" (default): the film renders the spectrum as the RGB; "pbrt_table": pbrt-v4's
    // interpolated 64³ table, for imported pbrt scenes (renderer/rgb2spec_pbrt.h).
    std::string up = p.get_enum("upsampling", {"exact", "pbrt_table"}, "exact");
    s = from_rgb(c, up == "pbrt_table" ? RgbUpsampling::PbrtTable : RgbUpsampling::Exact);
  } else if (p.has("blackbody")) {
    if (kind == SpectrumKind::Albedo) p.fail("blackbody", "a reflectance cannot be a blackbody");
    // Below ~100 K Planck's law is all but zero over 360-830 nm and its luminance normalisation
    // overflows; above 1e6 K the visible spectrum no longer changes shape.
    s = make_blackbody(p.get_float("blackbody", {}, Range::between(100, 1e6)), p.get_float("scale", 1.0, Range::non_negative()));
  } else if (p.has("d65")) {
    if (kind == SpectrumKind::Albedo) p.fail("d65", "a reflectance cannot be an illuminant");
    s = make_d65(p.get_float("d65", {}, Range::non_negative()));
  } else if (p.has("spectrum")) {
    const json& pts = p.get_json("spectrum");
    std::vector<float> nm, val;
    if (!pts.is_array() || pts.size() < 2) p.fail("spectrum", "expected at least two [nm, value] pairs");
    for (auto& q : pts) {
      if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number())
        p.fail("spectrum", "expected [nm, value] pairs");
      if (!fits_float(q[0].get<double>()) || !fits_float(q[1].get<double>()))
        p.fail("spectrum", "[nm, value] pairs must be finite and fit a float");
      if (!nm.empty() && q[0].get<float>() <= nm.back()) p.fail("spectrum", "wavelengths must increase");
      nm.push_back(q[0].get<float>());
      val.push_back(q[1].get<float>());
      if (val.back() < 0 || (kind == SpectrumKind::Albedo && val.back() > 1)) p.fail("spectrum", "value out of range");
    }
    s = make_piecewise_linear(nm, val);
  } else {
    p.fail("expected one of rgb, blackbody, d65, spectrum");
  }
  p.check_unused();
  check_magnitude(s->max_value(), owner, key);  // a blackbody's or a tabulated spectrum's scale
  return s;
}

TexturePtr parse_spectrum_texture(Params& owner, const std::string& key, SpectrumKind kind) {
  const json& v = owner.get_json(key);
  if (!v.is_object() || !v.contains("texture")) return make_constant_texture(parse_spectrum(owner, key, kind));
  Params p(v, owner.file(), owner.path_of(key));
  std::string type = p.get_string("texture");
  auto* f = TextureRegistry::instance().find(type);
  if (!f) p.fail("texture", "unknown texture \"" + type + "\": expected one of " + TextureRegistry::instance().joined_names());
  TexturePtr t = (*f)(p, kind);
  p.check_unused();
  return t;
}

}  // namespace sweep
