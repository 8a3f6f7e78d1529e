// Shared between the translator's files (not installed API): the pieces of pbrt state that the
// material, texture and spectrum mappings need.
#pragma once
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "renderer/pbrt/report.h"
#include "renderer/pbrt/translate.h"

namespace sweep::pbrt {

using nlohmann::json;

enum class SpectrumUse { Reflectance, Unbounded, Illuminant };

struct TextureTable {
  std::map<std::string, json> spectrum, scalar;  // name → Sweep value (spectrum, texture or number)
};

// A path from the scene as the JSON should hold it.
std::string output_path(const std::string& folder, const std::string& file, const ImportOptions& o);

// A spectrum-valued parameter (rgb, spectrum, blackbody, float, or a texture name) as a Sweep value;
// `def` if absent. For illuminants the result includes pbrt's normalisation to luminance `scale`.
json spectrum_param(Args& a, const std::string& name, SpectrumUse use, const json& def, const TextureTable& tex,
                    const ImportOptions& o, double scale = 1);
// A float parameter that may name a constant float texture.
double float_param(Args& a, const std::string& name, double def, const TextureTable& tex);

// Material "type" and MakeNamedMaterial's parameters → inline Sweep material.
json translate_material(Args& a, const std::string& type, const TextureTable& tex, const ImportOptions& o);
// Texture "name" "spectrum|float" "class" → entry of `tex`.
void translate_texture(Args& a, TextureTable& tex, const ImportOptions& o);

}  // namespace sweep::pbrt
