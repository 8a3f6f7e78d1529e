// The spec of a blur dataset (docs/dataset.md): a base scene, the item count, a root seed and
// what varies per item, each random quantity drawn from the item's own seed. Loading validates
// everything (one-line InputError naming the spec file and the JSON path) before anything is
// written; plan_item() is a pure function of (spec, item id), so every item can be reproduced
// alone, on any machine, in any shard.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sweep::study {

using json = nlohmann::json;

uint64_t splitmix64(uint64_t x);
// item_seed(id) = splitmix64(root_seed ^ splitmix64(id)) >> 11: 53 bits, exact as a double.
uint64_t item_seed(uint64_t root_seed, uint64_t id);
// Draw k of an item: (splitmix64(seed + k * 0x9E3779B97F4A7C15) >> 11) * 2^-53, in [0, 1).
double item_uniform(uint64_t seed, uint64_t k);

// A value or a distribution: {"uniform": [a, b]}, {"log_uniform": [a, b]}, {"int_uniform": [a, b]},
// {"choice": [...]}; anything else is a constant.
struct Distribution {
  enum class Kind { Constant, Uniform, LogUniform, IntUniform, Choice } kind = Kind::Constant;
  json constant;
  double a = 0, b = 0;
  std::vector<json> choices;
  bool random() const { return kind != Kind::Constant; }
  json draw(double u) const;
  // The largest |value| it can take, for numeric distributions (strict placement).
  double max_abs() const;
  double min_value() const;
  double max_value() const;
};

struct ObjectRanges {
  std::string name;
  int index = 0;
  std::optional<Distribution> s, speed, direction_deg, raster_x, raster_y;
};

struct DatasetSpec {
  std::string file;                 // the spec file
  std::string scene;                // the base scene, resolved against the spec's folder
  std::vector<std::string> set;     // overrides of the base scene
  int64_t items = 0;
  uint64_t root_seed = 0;
  std::optional<Distribution> spp, resolution, bokeh;
  std::vector<ObjectRanges> objects;
  std::vector<std::pair<std::string, Distribution>> vary;  // sorted by path
  Distribution noise_sigma;
  std::optional<Distribution> poisson_photons;
  std::optional<int> spectral_buckets;
  bool strict_placement = false;
  double pixel_pitch = 0;           // the base camera's sensor_width / film width (0: not given)
  json resolved;                    // the spec after overrides, as dataset.json stores it
};

// `overrides` are --set PATH=VALUE on the spec itself (e.g. "items=10").
DatasetSpec load_dataset_spec(const std::string& path, const std::vector<std::string>& overrides);
// The same from a JSON value (dataset.json's copy); `file` names it and is where paths resolve.
DatasetSpec dataset_spec_from_json(json spec, const std::string& file);

struct PlannedItem {
  int64_t id = 0;
  uint64_t seed = 0;
  int shard = 0;
  std::vector<std::string> overrides;  // of the base scene, after the spec's `set`
  json noise;                          // {"gaussian_sigma", "poisson_photons" (or null), "seed"}
  json to_json() const;
};

PlannedItem plan_item(const DatasetSpec& spec, int64_t id, int shards);
// The same item with every draw at the point `fixed_u` in [0, 1) of its distribution (all at the
// low end, the high end, ...): the spec's validation loads such items (a negative fixed_u draws as
// plan_item does).
PlannedItem plan_item_at(const DatasetSpec& spec, int64_t id, int shards, double fixed_u);

}  // namespace sweep::study
