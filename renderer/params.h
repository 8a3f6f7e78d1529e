// Typed, path-aware access to one JSON object of a scene file. Every read records the key, so a
// factory can end with check_unused(): a misspelt key is an error naming the file and JSON path,
// never a silent default (pbrt-v4's ParameterDictionary does the same).
#pragma once
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "renderer/error.h"
#include "renderer/math.h"

namespace sweep {

using json = nlohmann::json;

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range unit() { return {0, 1, false, false}; }
  static Range at_least(double v) { return {v, std::numeric_limits<double>::infinity(), false, false}; }
  static Range between(double lo, double hi) { return {lo, hi, false, false}; }
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const;
};

// A finite double that converts to a finite float without flushing a non-zero value to zero.
bool fits_float(double d);

class Params {
 public:
  // `file` is the scene file (for messages and for resolving relative paths); `path` is the JSON
  // path of this object, e.g. "objects[2].material".
  Params(const json& object, std::string file, std::string path);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string path_of(const std::string& key) const;
  const json& raw() const { return *j_; }

  bool has(const std::string& key) const;
  double get_number(const std::string& key, std::optional<double> fallback = {}, Range r = {});
  // As get_number, and the value must survive the conversion to float: 1e39 would become inf
  // and 1e-50 zero, past a range check done on the double.
  float get_float(const std::string& key, std::optional<double> fallback = {}, Range r = {});
  int get_int(const std::string& key, std::optional<int> fallback = {}, Range r = {});
  // A seed: a whole number from 0 to 2^53, the range EXR headers (doubles) hold exactly. Checked
  // on the JSON integer itself, so 2^53 + 1 is refused rather than rounded to 2^53 as a double.
  uint64_t get_seed(const std::string& key, uint64_t fallback);
  bool get_bool(const std::string& key, std::optional<bool> fallback = {});
  std::string get_string(const std::string& key, std::optional<std::string> fallback = {});
  // One of `choices`; the error lists them.
  std::string get_enum(const std::string& key, const std::vector<std::string>& choices,
                       std::optional<std::string> fallback = {});
  Vec3 get_vec3(const std::string& key, std::optional<Vec3> fallback = {});
  Vec2 get_vec2(const std::string& key, std::optional<Vec2> fallback = {});
  std::vector<double> get_numbers(const std::string& key, size_t min_count = 0);
  // A file path, resolved relative to the scene file's folder; the file must exist.
  std::string get_file(const std::string& key);
  // Marks a key as read and returns its JSON value (which must exist).
  const json& get_json(const std::string& key);

  // A nested object; the child records its own reads, check it with check_unused() too.
  Params child(const std::string& key);
  std::vector<Params> children(const std::string& key);  // an array of objects

  // Throws an InputError naming the first key nobody read.
  void check_unused() const;
  // The first key nobody read ("" if none): for messages that say which other type takes it.
  std::string first_unused() const;
  bool was_read(const std::string& key) const { return used_.count(key) > 0; }
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  [[noreturn]] void fail(const std::string& message) const;

 private:
  const json& need(const std::string& key) const;
  const json* j_;
  std::string file_, path_;
  mutable std::set<std::string> used_;
};

}  // namespace sweep
