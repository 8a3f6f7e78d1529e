#include "renderer/params.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "renderer/input_file.h"

namespace sweep {

std::string Range::describe() const {
  std::ostringstream o;
  if (std::isinf(hi)) o << (lo_open ? "> " : ">= ") << lo;
  else if (std::isinf(lo)) o << (hi_open ? "< " : "<= ") << hi;
  else o << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  return o.str();
}

Params::Params(const json& object, std::string file, std::string path)
    : j_(&object), file_(std::move(file)), path_(std::move(path)) {
  if (!j_->is_object()) fail("expected an object, got " + std::string(j_->type_name()));
}

std::string Params::path_of(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void Params::fail(const std::string& key, const std::string& message) const {
  throw InputError(located(file_, path_of(key), message));
}
void Params::fail(const std::string& message) const {
  throw InputError(located(file_, path_.empty() ? "(top level)" : path_, message));
}

bool Params::has(const std::string& key) const { return j_->contains(key); }

const json& Params::need(const std::string& key) const {
  auto it = j_->find(key);
  if (it == j_->end()) fail(key, "missing required value");
  used_.insert(key);
  return *it;
}

const json& Params::get_json(const std::string& key) { return need(key); }

static std::string type_of(const json& v) { return v.type_name(); }

double Params::get_number(const std::string& key, std::optional<double> fallback, Range r) {
  if (!has(key)) {
    if (fallback) return *fallback;
    need(key);
  }
  const json& v = need(key);
  if (!v.is_number()) fail(key, "expected a number, got " + type_of(v));
  double d = v.get<double>();
  if (!std::isfinite(d)) fail(key, "expected a finite number");
  if (!r.contains(d)) {
    std::ostringstream o;
    o << "value " << d << " out of range: must be " << r.describe();
    fail(key, o.str());
  }
  return d;
}

bool fits_float(double d) {
  double a = std::abs(d);
  return a <= double(std::numeric_limits<float>::max()) && (a == 0 || a >= double(std::numeric_limits<float>::min()));
}

float Params::get_float(const std::string& key, std::optional<double> fallback, Range r) {
  double d = get_number(key, fallback, r);
  if (!fits_float(d)) {
    std::ostringstream o;
    o << "value " << d << " does not fit a float (magnitude 1.2e-38 to 3.4e38, or 0)";
    fail(key, o.str());
  }
  float f = float(d);
  if (!r.contains(double(f))) {  // rounding to float can cross an open bound
    std::ostringstream o;
    o << "value " << d << " out of range as a float: must be " << r.describe();
    fail(key, o.str());
  }
  return f;
}

uint64_t Params::get_seed(const std::string& key, uint64_t fallback) {
  if (!has(key)) return fallback;
  const json& v = need(key);
  constexpr uint64_t kMax = uint64_t(1) << 53;
  // Parsed, a whole number is unsigned; built in memory (a Python dict) it may be signed.
  if (v.is_number_integer() && v.get<long double>() >= 0 && v.get<long double>() <= (long double)kMax) return v.get<uint64_t>();
  // A whole number written as 12.0 (a fraction so close to a whole number that it parses as one,
  // 4503599627370496.5, is taken as that number: the JSON parser has already rounded it).
  if (v.is_number_float() && v.get<double>() >= 0 && v.get<double>() < double(kMax) && v.get<double>() == std::floor(v.get<double>()))
    return uint64_t(v.get<double>());
  fail(key, "expected an integer from 0 to 2^53, got " + v.dump());
}

int Params::get_int(const std::string& key, std::optional<int> fallback, Range r) {
  if (!has(key)) {
    if (fallback) return *fallback;
    need(key);
  }
  const json& v = need(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + type_of(v));
  long long d = v.get<long long>();
  if (!r.contains(double(d)) || d > std::numeric_limits<int>::max() || d < std::numeric_limits<int>::min()) {
    std::ostringstream o;
    o << "value " << d << " out of range: must be " << r.describe();
    fail(key, o.str());
  }
  return int(d);
}

bool Params::get_bool(const std::string& key, std::optional<bool> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    need(key);
  }
  const json& v = need(key);
  if (!v.is_boolean()) fail(key, "expected true or false, got " + type_of(v));
  return v.get<bool>();
}

std::string Params::get_string(const std::string& key, std::optional<std::string> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    need(key);
  }
  const json& v = need(key);
  if (!v.is_string()) fail(key, "expected a string, got " + type_of(v));
  return v.get<std::string>();
}

std::string Params::get_enum(const std::string& key, const std::vector<std::string>& choices,
                             std::optional<std::string> fallback) {
  std::string s = get_string(key, fallback);
  for (auto& c : choices)
    if (c == s) return s;
  std::string list;
  for (auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "unknown value \"" + s + "\": expected one of " + list);
}

std::vector<double> Params::get_numbers(const std::string& key, size_t min_count) {
  const json& v = need(key);
  if (!v.is_array()) fail(key, "expected an array of numbers, got " + type_of(v));
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) fail(key + "[" + std::to_string(i) + "]", "expected a number, got " + type_of(v[i]));
    double d = v[i].get<double>();
    if (!std::isfinite(d)) fail(key + "[" + std::to_string(i) + "]", "expected a finite number");
    if (!fits_float(d)) fail(key + "[" + std::to_string(i) + "]", "does not fit a float (magnitude 1.2e-38 to 3.4e38, or 0)");
    out.push_back(d);
  }
  if (out.size() < min_count) fail(key, "expected at least " + std::to_string(min_count) + " numbers");
  return out;
}

Vec3 Params::get_vec3(const std::string& key, std::optional<Vec3> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    need(key);
  }
  auto v = get_numbers(key);
  if (v.size() != 3) fail(key, "expected 3 numbers, got " + std::to_string(v.size()));
  return {float(v[0]), float(v[1]), float(v[2])};
}

Vec2 Params::get_vec2(const std::string& key, std::optional<Vec2> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    need(key);
  }
  auto v = get_numbers(key);
  if (v.size() != 2) fail(key, "expected 2 numbers, got " + std::to_string(v.size()));
  return {float(v[0]), float(v[1])};
}

std::string Params::get_file(const std::string& key) {
  std::string name = get_string(key);
  std::filesystem::path p(name);
  if (p.is_relative() && !file_.empty()) p = std::filesystem::path(file_).parent_path() / p;
  if (std::string why = input_file_problem(p.string()); !why.empty()) fail(key, why + ": " + p.string());
  return p.string();
}

Params Params::child(const std::string& key) {
  const json& v = need(key);
  if (!v.is_object()) fail(key, "expected an object, got " + type_of(v));
  return Params(v, file_, path_of(key));
}

std::vector<Params> Params::children(const std::string& key) {
  const json& v = need(key);
  if (!v.is_array()) fail(key, "expected an array of objects, got " + type_of(v));
  std::vector<Params> out;
  for (size_t i = 0; i < v.size(); ++i) {
    std::string p = path_of(key) + "[" + std::to_string(i) + "]";
    if (!v[i].is_object()) throw InputError(located(file_, p, "expected an object, got " + type_of(v[i])));
    out.emplace_back(v[i], file_, p);
  }
  return out;
}

std::string Params::first_unused() const {
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    // Keys starting with '_' or "comment" are annotations for people; JSON has no comments.
    if (it.key().rfind("_", 0) == 0 || it.key() == "comment") continue;
    if (!used_.count(it.key())) return it.key();
  }
  return "";
}

void Params::check_unused() const {
  if (std::string k = first_unused(); !k.empty()) fail(k, "unknown key");
}

}  // namespace sweep
