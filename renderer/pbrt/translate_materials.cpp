// Materials, textures and spectra of pbrt-v4 (src/pbrt/materials.cpp, textures.cpp,
// util/spectrum.cpp) mapped onto Sweep's (renderer/materials/, renderer/textures/, scenes/README.md).
#include <cmath>
#include <filesystem>

#include "renderer/error.h"
#include "renderer/image_io.h"
#include "renderer/input_file.h"
#include "renderer/pbrt/lexer.h"
#include "renderer/pbrt/translate_internal.h"
#include "renderer/spectrum.h"

namespace sweep::pbrt {
namespace {

namespace fs = std::filesystem;

// Wavelength/value pairs of a spectrum file (pbrt: numbers in pairs, '#' comments).
std::vector<double> read_spectrum_file(const std::string& path, const Loc& at) {
  std::string text;
  try {
    text = read_text_input(path, "spectrum file", size_t(1) << 20);
  } catch (const InputError& e) {
    fail_at(at, e.what());
  }
  Lexer lx(text, path);
  std::vector<double> v;
  for (Token t = lx.next(); t.kind != TokenKind::End; t = lx.next()) v.push_back(parse_number(t));
  if (v.size() < 2 || v.size() % 2) fail_at(at, path + ": a spectrum file needs wavelength/value pairs");
  return v;
}

json pairs_json(const std::vector<double>& v, const Loc& at, double factor) {
  json a = json::array();
  for (size_t i = 0; i + 1 < v.size(); i += 2) {
    if (i > 0 && v[i] <= v[i - 2]) fail_at(at, "spectrum wavelengths must increase");
    a.push_back({v[i], v[i + 1] * factor});
  }
  return {{"spectrum", a}};
}

// Luminance of a piecewise-linear spectrum relative to the CIE Y integral (1 nm steps over
// 360-830 nm, pbrt's range), what pbrt's SpectrumToPhotometric divides an emitter by.
double luminance(const std::vector<double>& v) {
  double num = 0, den = 0;
  for (int l = 360; l <= 830; ++l) {
    double s;
    if (l <= v[0]) s = v[1];
    else if (l >= v[v.size() - 2]) s = v.back();
    else {
      size_t i = 0;
      while (v[i + 2] < l) i += 2;
      double t = (l - v[i]) / (v[i + 2] - v[i]);
      s = v[i + 1] * (1 - t) + v[i + 3] * t;
    }
    num += cie_y(float(l)) * s;
    den += cie_y(float(l));
  }
  return num / den;
}

}  // namespace

std::string output_path(const std::string& folder, const std::string& file, const ImportOptions& o) {
  fs::path p(file);
  if (p.is_relative()) p = fs::path(folder) / p;
  p = fs::absolute(p).lexically_normal();
  if (o.out_folder.empty()) return p.string();
  return p.lexically_relative(fs::absolute(o.out_folder).lexically_normal()).string();
}

json spectrum_param(Args& a, const std::string& name, SpectrumUse use, const json& def, const TextureTable& tex,
                    const ImportOptions& o, double scale) {
  const Param* p = a.find(name);
  if (!p) return def;
  const bool light = use == SpectrumUse::Illuminant;
  if (p->type == "texture") {
    if (light) a.fail(name, "a light's spectrum cannot be a texture");
    auto s = tex.spectrum.find(p->strs.at(0));
    if (s != tex.spectrum.end()) return s->second;
    auto f = tex.scalar.find(p->strs[0]);
    if (f != tex.scalar.end()) return f->second;
    a.fail(name, "no texture named \"" + p->strs[0] + "\"");
  }
  if (p->type == "float") {
    if (p->nums.size() != 1) a.fail(name, "expected one value");
    if (light) return {{"d65", p->nums[0] * scale}};
    return p->nums[0];
  }
  if (p->type == "rgb" || p->type == "color") {
    if (p->nums.size() != 3) a.fail(name, "expected three values");
    json rgb = {p->nums[0], p->nums[1], p->nums[2]};
    if (use == SpectrumUse::Reflectance) {
      bool clamped = false;
      for (auto& c : rgb) {
        double x = c.get<double>();
        if (x < 0 || x > 1) clamped = true;
        c = std::min(1.0, std::max(0.0, x));
      }
      if (clamped) a.note(name, Status::Approximated, "RGB reflectance clamped to [0, 1]");
      if (o.pbrt_colors) return {{"rgb", rgb}, {"upsampling", "pbrt_table"}};
      return rgb;
    }
    if (use == SpectrumUse::Unbounded) {
      a.note(name, Status::Approximated, "an RGB index taken as its mean (Sweep indices are spectra, not RGB)");
      return (p->nums[0] + p->nums[1] + p->nums[2]) / 3;
    }
    // pbrt's RGBIlluminantSpectrum: the RGB's sigmoid spectrum times the colour space's illuminant
    // (D65 normalised to luminance 1, then divided by SpectrumToPhotometric of it): exactly Sweep's
    // emitter RGB, "times D65 of luminance 1".
    if (o.pbrt_colors) return {{"rgb", rgb}, {"scale", scale}, {"upsampling", "pbrt_table"}};
    return {{"rgb", rgb}, {"scale", scale}};
  }
  if (p->type == "blackbody") {
    if (p->nums.size() != 1 || p->nums[0] <= 0) a.fail(name, "expected one positive temperature");
    if (!light) {
      a.note(name, Status::Approximated, "a blackbody reflectance as its normalised luminance");
      return 0.5;
    }
    // pbrt normalises Planck's law to a peak of 1 and then divides an emitter by its luminance:
    // luminance `scale`, Sweep's {"blackbody": K, "scale": s}.
    return {{"blackbody", p->nums[0]}, {"scale", scale}};
  }
  if (p->type == "spectrum") {
    if (!p->strs.empty()) {
      const std::string& n = p->strs[0];
      if (n == "stdillum-D65" && light) return {{"d65", scale}};
      if (n.rfind("metal-", 0) == 0 || n.rfind("glass-", 0) == 0) return n;  // the material decides
      std::vector<double> v = read_spectrum_file(fs::path(n).is_relative() ? (fs::path(a.directive().folder) / n).string() : n, p->loc);
      double f = light ? scale / std::max(1e-30, luminance(v)) : 1;
      return pairs_json(v, p->loc, f);
    }
    if (p->nums.size() < 2) a.fail(name, "expected wavelength/value pairs");
    double f = light ? scale / std::max(1e-30, luminance(p->nums)) : 1;
    return pairs_json(p->nums, p->loc, f);
  }
  a.fail(name, "parameter type \"" + p->type + "\" is not a spectrum");
}

double float_param(Args& a, const std::string& name, double def, const TextureTable& tex) {
  const Param* p = a.find(name);
  if (!p) return def;
  if (p->type == "texture") {
    auto it = tex.scalar.find(p->strs.at(0));
    if (it != tex.scalar.end() && it->second.is_number()) return it->second.get<double>();
    a.note(name, Status::Approximated, "a varying float texture replaced by the default " + std::to_string(def));
    return def;
  }
  if (p->type != "float" || p->nums.size() != 1) a.fail(name, "expected one float");
  return p->nums[0];
}

namespace {

// pbrt's microfacet roughness: alpha = sqrt(roughness) when remaproughness (default true),
// TrowbridgeReitzDistribution::RoughnessToAlpha (src/pbrt/util/scattering.h). Sweep's GGX takes α.
void roughness(Args& a, json& m, const TextureTable& tex, double def) {
  bool remap = a.get_bool("remaproughness", true);
  double r = float_param(a, "roughness", def, tex);
  double u = float_param(a, "uroughness", r, tex), v = float_param(a, "vroughness", r, tex);
  auto alpha = [&](double x) { return remap ? std::sqrt(std::max(0.0, x)) : x; };
  if (u == v) {
    if (alpha(u) > 0) m["roughness"] = alpha(u);
  } else {
    m["alpha_x"] = alpha(u);
    m["alpha_y"] = alpha(v);
  }
}

// A dielectric index: a number, a named glass, or a spectrum.
json ior_value(Args& a, const TextureTable& tex, const ImportOptions& o) {
  json eta = spectrum_param(a, "eta", SpectrumUse::Unbounded, 1.5, tex, o);
  if (eta.is_string()) {
    std::string n = eta.get<std::string>();
    if (n == "glass-BK7") {
      a.note("eta", Status::Translated, "Sweep's BK7 (Sellmeier, SCHOTT), pbrt's glass-BK7 table");
      return "BK7";
    }
    a.note("eta", Status::Approximated, "named spectrum " + n + " has no Sweep data: index 1.5");
    return 1.5;
  }
  if (eta.is_object()) {
    // A tabulated index: Sweep takes Cauchy or Sellmeier forms only; the value at 550 nm.
    const json& s = eta["spectrum"];
    double v = s[0][1].get<double>();
    for (size_t i = 0; i + 1 < s.size(); ++i)
      if (s[i][0].get<double>() <= 550 && s[i + 1][0].get<double>() >= 550) {
        double t = (550 - s[i][0].get<double>()) / (s[i + 1][0].get<double>() - s[i][0].get<double>());
        v = s[i][1].get<double>() * (1 - t) + s[i + 1][1].get<double>() * t;
      }
    a.note("eta", Status::Approximated, "tabulated index taken at 550 nm (no dispersion)");
    return v;
  }
  return eta;
}

}  // namespace

json translate_material(Args& a, const std::string& type, const TextureTable& tex, const ImportOptions& o) {
  for (const char* n : {"displacement", "normalmap"})
    if (a.has(n)) a.note(n, Status::Ignored, "Sweep has no bump or normal mapping");
  if (type == "diffuse") {
    return {{"type", "diffuse"}, {"reflectance", spectrum_param(a, "reflectance", SpectrumUse::Reflectance, 0.5, tex, o)}};
  }
  if (type == "dielectric" || type == "thindielectric") {
    json ior = ior_value(a, tex, o);
    json m = {{"type", "dielectric"}, {"ior", ior}};
    if (type == "thindielectric") {
      a.directive_status(Status::Approximated, "a thin dielectric (two parallel interfaces) as one smooth dielectric interface");
      return m;
    }
    json r = json::object();
    roughness(a, r, tex, 0);
    if (!r.empty()) {
      if (!ior.is_number()) {
        a.directive_status(Status::Approximated, "rough and dispersive: Sweep's rough_dielectric takes a constant index, rendered smooth");
        return m;
      }
      r["type"] = "rough_dielectric";
      r["ior"] = ior;
      if (!r.contains("roughness") && !r.contains("alpha_x")) r["roughness"] = 0;
      return r;
    }
    return m;
  }
  if (type == "conductor") {
    json m = {{"type", "conductor"}};
    if (a.has("reflectance")) {
      a.note("reflectance", Status::Approximated, "Sweep's conductor has no reflectance form: gold's index used");
      a.directive_status(Status::Approximated, "reflectance-specified conductor rendered as Au");
      m["metal"] = "Au";
    } else {
      json eta = spectrum_param(a, "eta", SpectrumUse::Unbounded, "metal-Cu-eta", tex, o);
      json k = spectrum_param(a, "k", SpectrumUse::Unbounded, "metal-Cu-k", tex, o);
      auto metal_of = [](const json& j, const char* suffix) -> std::string {
        if (!j.is_string()) return "";
        std::string s = j.get<std::string>();
        for (const char* mname : {"Au", "Ag", "Cu", "Al"})
          if (s == std::string("metal-") + mname + suffix) return mname;
        return "?";
      };
      std::string me = metal_of(eta, "-eta"), mk = metal_of(k, "-k");
      if (!me.empty() && me == mk && me != "?") {
        m["metal"] = me;
        const char* how = "Sweep's table for the metal (Hagemann, Gudat & Kunz 1974, scenes/data/ior), not pbrt's own";
        a.note("eta", Status::Approximated, how);
        a.note("k", Status::Approximated, how);
        if (!a.has("eta")) a.directive_status(Status::Approximated, std::string("pbrt's default copper: ") + how);
      } else if (!eta.is_string() && !k.is_string()) {
        m["n"] = eta;
        m["k"] = k;
      } else {
        a.directive_status(Status::Approximated, "named spectra without Sweep data: rendered as Au");
        m["metal"] = "Au";
      }
    }
    roughness(a, m, tex, 0);
    return m;
  }
  if (type == "coateddiffuse") {
    json m = {{"type", "plastic"}, {"reflectance", spectrum_param(a, "reflectance", SpectrumUse::Reflectance, 0.5, tex, o)}};
    json ior = ior_value(a, tex, o);
    m["ior"] = ior.is_number() ? ior : json(1.5);
    json r = json::object();
    roughness(a, r, tex, 0);
    for (const char* n : {"thickness", "albedo", "g", "maxdepth", "nsamples"})
      if (a.has(n)) a.note(n, Status::Ignored, "Sweep's plastic has no layer medium");
    a.directive_status(Status::Approximated,
                       std::string("pbrt's stochastic layered BSDF as Sweep's plastic (smooth coating over Lambertian, "
                                   "internal bounces in closed form)") + (r.empty() ? "" : "; coating roughness dropped"));
    return m;
  }
  if (type == "interface" || type == "" || type == "none") {
    // No surface at all: a cut-out that passes everything.
    return {{"type", "thin_sheet"}, {"alpha", 0}};
  }
  a.directive_status(Status::Approximated, "material \"" + type + "\" is outside the subset: diffuse 0.5");
  return {{"type", "diffuse"}, {"reflectance", 0.5}};
}

void translate_texture(Args& a, TextureTable& tex, const ImportOptions& o) {
  const Directive& d = a.directive();
  const std::string& name = d.strs[0];
  const std::string& kind = d.strs[1];
  const std::string& cls = d.strs[2];
  if (kind != "spectrum" && kind != "float") fail_at(d.loc, "texture kind \"" + kind + "\": expected spectrum or float");
  auto& table = kind == "spectrum" ? tex.spectrum : tex.scalar;
  const SpectrumUse use = SpectrumUse::Reflectance;
  auto value = [&](const std::string& p, json def) {
    if (kind == "float") {
      if (a.has(p)) {
        const Param* q = a.find(p);
        if (q->type == "texture") {
          auto it = tex.scalar.find(q->strs.at(0));
          if (it == tex.scalar.end()) a.fail(p, "no float texture named \"" + q->strs[0] + "\"");
          return it->second;
        }
        if (q->nums.size() != 1) a.fail(p, "expected one float");
        return json(q->nums[0]);
      }
      return def;
    }
    return spectrum_param(a, p, use, def, tex, o);
  };
  double us = a.get_float("uscale", 1), vs = a.get_float("vscale", 1);
  double ud = a.get_float("udelta", 0), vd = a.get_float("vdelta", 0);
  std::string mapping = a.get_string("mapping", "uv");
  if (mapping != "uv") a.note("mapping", Status::Approximated, "only uv mapping: " + mapping + " taken as uv");
  if (ud != 0 || vd != 0) {
    a.note("udelta", Status::Ignored, "Sweep textures have no uv offset");
    a.note("vdelta", Status::Ignored, "Sweep textures have no uv offset");
  }
  if (cls == "constant") {
    table[name] = value("value", 1.0);
  } else if (cls == "checkerboard") {
    if (a.get_int("dimension", 2) != 2) a.note("dimension", Status::Approximated, "3D checkerboard as 2D");
    json t = {{"texture", "checker"}, {"color0", value("tex1", 1.0)}, {"color1", value("tex2", 0.0)}, {"scale", us}};
    if (us != vs) a.note("vscale", Status::Approximated, "Sweep's checker has one scale: uscale used");
    if (!t["color0"].is_number() && !t["color0"].is_array()) a.note("tex1", Status::Approximated, "a textured check");
    a.directive_status(Status::Approximated, "pbrt box-filters the checks over the ray footprint; Sweep point-samples (same except at edges)");
    table[name] = t;
  } else if (cls == "imagemap") {
    std::string file = a.get_string("filename", "");
    if (file.empty()) a.fail("filename", "imagemap needs a filename");
    std::string enc = a.get_string("encoding", stores_linear_values(file) ? "linear" : "sRGB");
    json t = {{"texture", "image"}, {"file", output_path(d.folder, file, o)}};
    if (enc == "sRGB") t["encoding"] = "srgb";
    else if (enc == "linear") t["encoding"] = "linear";
    else {
      t["encoding"] = "srgb";
      a.note("encoding", Status::Approximated, "encoding " + enc + " read as sRGB");
    }
    double scale = a.get_float("scale", 1);
    if (scale != 1) t["scale"] = scale;
    if (a.get_bool("invert", false)) a.note("invert", Status::Ignored, "Sweep image textures do not invert");
    std::string wrap = a.get_string("wrap", "repeat");
    if (wrap == "repeat" || wrap == "clamp") t["wrap"] = wrap;
    else {
      t["wrap"] = "clamp";
      a.note("wrap", Status::Approximated, "wrap " + wrap + " as clamp");
    }
    std::string filter = a.get_string("filter", "bilinear");
    if (filter != "bilinear") a.note("filter", Status::Approximated, "filter " + filter + " as bilinear");
    if (o.pbrt_colors)
      a.note("filename", Status::Approximated, "texels get Sweep's exact RGB fit: --pbrt-colors covers RGB constants only");
    if (us != 1 || vs != 1) {
      a.note("uscale", Status::Ignored, "Sweep image textures have no uv scale");
      a.note("vscale", Status::Ignored, "Sweep image textures have no uv scale");
    }
    if (kind == "float") a.note("filename", Status::Approximated, "a float image texture used as grey");
    table[name] = t;
  } else if (cls == "scale") {
    json t = value("tex", 1.0);
    json s = kind == "float" ? value("scale", 1.0) : json(float_param(a, "scale", 1, tex));
    if (t.is_number() && s.is_number()) table[name] = t.get<double>() * s.get<double>();
    else if (t.is_array() && s.is_number()) {
      for (auto& c : t) c = c.get<double>() * s.get<double>();
      table[name] = t;
    } else if (t.is_object() && t.value("texture", "") == "image" && s.is_number()) {
      t["scale"] = t.value("scale", 1.0) * s.get<double>();
      table[name] = t;
    } else {
      a.directive_status(Status::Approximated, "a product of two varying textures: the first alone");
      table[name] = t;
    }
  } else {
    a.directive_status(Status::Approximated, "texture class \"" + cls + "\" is outside the subset: constant 0.5");
    table[name] = 0.5;
  }
}

}  // namespace sweep::pbrt
