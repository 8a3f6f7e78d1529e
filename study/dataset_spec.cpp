#include "study/dataset_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "renderer/error.h"
#include "renderer/input_file.h"
#include "renderer/params.h"
#include "renderer/scene.h"

namespace sweep::study {
namespace {

constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ull;

[[noreturn]] void fail(const std::string& file, const std::string& path, const std::string& msg) {
  throw InputError(file + ": " + path + ": " + msg);
}

Distribution parse_distribution(const json& v, const std::string& file, const std::string& path) {
  Distribution d;
  if (!v.is_object() || v.size() != 1) {
    d.constant = v;
    return d;
  }
  const std::string key = v.begin().key();
  const json& arg = v.begin().value();
  const std::string p = path + "." + key;
  if (key == "choice") {
    if (!arg.is_array() || arg.empty()) fail(file, p, "expected a non-empty array of values");
    d.kind = Distribution::Kind::Choice;
    for (auto& c : arg) d.choices.push_back(c);
    return d;
  }
  static const std::map<std::string, Distribution::Kind> kinds = {
      {"uniform", Distribution::Kind::Uniform}, {"log_uniform", Distribution::Kind::LogUniform},
      {"int_uniform", Distribution::Kind::IntUniform}};
  auto it = kinds.find(key);
  if (it == kinds.end()) {
    d.constant = v;  // an object value (e.g. a bokeh object) is a constant
    return d;
  }
  if (!arg.is_array() || arg.size() != 2 || !arg[0].is_number() || !arg[1].is_number())
    fail(file, p, "expected [a, b], two numbers");
  d.kind = it->second;
  d.a = arg[0].get<double>(), d.b = arg[1].get<double>();
  if (!std::isfinite(d.a) || !std::isfinite(d.b)) fail(file, p, "bounds must be finite");
  if (!(d.a <= d.b)) fail(file, p, "empty range: a must not exceed b");
  // [-1e308, 1e308] drew NaN (b - a overflows), which became a "null" override.
  if (!std::isfinite(d.b - d.a)) fail(file, p, "range too wide: b - a overflows a double");
  if (d.kind == Distribution::Kind::LogUniform && !(d.a > 0)) fail(file, p, "log_uniform needs a > 0");
  if (d.kind == Distribution::Kind::IntUniform) {
    if (d.a != std::floor(d.a) || d.b != std::floor(d.b)) fail(file, p, "int_uniform bounds must be integers");
    if (std::abs(d.a) > 1e15 || std::abs(d.b) > 1e15) fail(file, p, "int_uniform bounds must lie within +-1e15");
  }
  return d;
}

// A distribution whose every value must be a finite number (a speed, an angle, a noise level): a
// constant or a choice that is a string or an array would otherwise only fail once an item is
// drawn or rendered, as an internal error. `null_allowed`: null is a value too (no Poisson noise).
Distribution parse_number_distribution(const json& v, const std::string& file, const std::string& path, bool null_allowed = false) {
  Distribution d = parse_distribution(v, file, path);
  auto check = [&](const json& x, const std::string& p) {
    if (null_allowed && x.is_null()) return;
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      fail(file, p, std::string("expected a number") + (null_allowed ? " or null" : "") + ", got " + x.dump().substr(0, 40));
  };
  if (d.kind == Distribution::Kind::Constant) check(d.constant, path);
  if (d.kind == Distribution::Kind::Choice)
    for (size_t i = 0; i < d.choices.size(); ++i) check(d.choices[i], path + ".choice[" + std::to_string(i) + "]");
  return d;
}

std::string value_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

}  // namespace

uint64_t splitmix64(uint64_t x) {
  x += kGolden;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t item_seed(uint64_t root_seed, uint64_t id) { return splitmix64(root_seed ^ splitmix64(id)) >> 11; }

double item_uniform(uint64_t seed, uint64_t k) { return double(splitmix64(seed + k * kGolden) >> 11) * 0x1p-53; }

json Distribution::draw(double u) const {
  switch (kind) {
    case Kind::Constant: return constant;
    case Kind::Uniform: return a + (b - a) * u;
    case Kind::LogUniform: return std::exp(std::log(a) + (std::log(b) - std::log(a)) * u);
    case Kind::IntUniform: return int64_t(std::min(b, a + std::floor(u * (b - a + 1))));
    case Kind::Choice: return choices[std::min(choices.size() - 1, size_t(u * double(choices.size())))];
  }
  return constant;
}

double Distribution::min_value() const {
  if (kind == Kind::Constant) return constant.is_number() ? constant.get<double>() : 0;
  if (kind == Kind::Choice) {
    double m = INFINITY;
    for (auto& c : choices)
      if (c.is_number()) m = std::min(m, c.get<double>());
    return m;
  }
  return a;
}

double Distribution::max_value() const {
  if (kind == Kind::Constant) return constant.is_number() ? constant.get<double>() : 0;
  if (kind == Kind::Choice) {
    double m = -INFINITY;
    for (auto& c : choices)
      if (c.is_number()) m = std::max(m, c.get<double>());
    return m;
  }
  return b;
}

double Distribution::max_abs() const { return std::max(std::abs(min_value()), std::abs(max_value())); }

DatasetSpec load_dataset_spec(const std::string& path, const std::vector<std::string>& overrides) {
  json j = parse_json_input(read_text_input(path, "dataset spec"), path);
  for (const auto& o : overrides) apply_override(j, o, path);
  return dataset_spec_from_json(std::move(j), path);
}

DatasetSpec dataset_spec_from_json(json j, const std::string& file) {
  DatasetSpec s;
  s.file = file;
  if (!j.is_object()) fail(file, "(top level)", "expected a JSON object");
  s.resolved = j;
  Params p(j, file, "");
  const std::string folder = std::filesystem::path(file).parent_path().string();
  auto resolve = [&](const std::string& f) { return f.empty() || f[0] == '/' || folder.empty() ? f : folder + "/" + f; };
  s.scene = resolve(p.get_string("scene"));
  if (p.has("set")) {
    const json& set = p.get_json("set");
    if (!set.is_array()) p.fail("set", "expected an array of \"PATH=VALUE\" strings");
    for (size_t i = 0; i < set.size(); ++i) {
      if (!set[i].is_string()) fail(file, "set[" + std::to_string(i) + "]", "expected a \"PATH=VALUE\" string");
      s.set.push_back(set[i].get<std::string>());
    }
  }
  // At most 10^7 items: plan.jsonl holds a line of ~0.5 kB per item (5 GB at the limit).
  s.items = int64_t(p.get_number("items", std::nullopt, Range::between(1, 1e7)));
  if (double(s.items) != p.raw()["items"].get<double>()) p.fail("items", "expected a whole number");
  s.root_seed = p.get_seed("root_seed", 0);
  if (p.has("spp")) s.spp = parse_distribution(p.get_json("spp"), file, "spp");
  if (p.has("resolution")) s.resolution = parse_distribution(p.get_json("resolution"), file, "resolution");
  if (p.has("bokeh")) s.bokeh = parse_distribution(p.get_json("bokeh"), file, "bokeh");
  s.noise_sigma.constant = 1e-3;
  if (p.has("noise")) {
    Params np = p.child("noise");
    if (np.has("gaussian_sigma")) s.noise_sigma = parse_number_distribution(np.get_json("gaussian_sigma"), file, "noise.gaussian_sigma");
    if (np.has("poisson_photons") && !np.raw()["poisson_photons"].is_null())
      s.poisson_photons = parse_number_distribution(np.get_json("poisson_photons"), file, "noise.poisson_photons", true);
    else if (np.has("poisson_photons"))
      np.get_json("poisson_photons");
    np.check_unused();
    if (s.noise_sigma.min_value() < 0) fail(file, "noise.gaussian_sigma", "must be >= 0");
    if (s.poisson_photons && !(s.poisson_photons->min_value() > 0)) fail(file, "noise.poisson_photons", "must be > 0");
  }
  if (p.has("spectral")) {
    Params sp = p.child("spectral");
    s.spectral_buckets = sp.get_int("buckets", 16, Range::between(1, 4700));
    sp.check_unused();
  }
  s.strict_placement = p.get_bool("strict_placement", false);
  if (p.has("vary")) {
    const json& v = p.get_json("vary");
    if (!v.is_object()) p.fail("vary", "expected an object {\"scene.path\": distribution}");
    for (auto it = v.begin(); it != v.end(); ++it)
      s.vary.emplace_back(it.key(), parse_distribution(it.value(), file, "vary." + it.key()));
    std::sort(s.vary.begin(), s.vary.end(), [](auto& a, auto& b) { return a.first < b.first; });
  }

  // The base scene: it must load, and the spec's objects must exist in it with a placement.
  auto base = load_scene(s.scene, s.set);
  const json& cam = base->resolved["camera"];
  if (cam.contains("sensor_width") && cam["sensor_width"].is_number())
    s.pixel_pitch = cam["sensor_width"].get<double>() / base->film.width;
  if (p.has("objects")) {
    const json& objs = p.get_json("objects");
    if (!objs.is_object()) p.fail("objects", "expected an object {\"name\": {\"s\": ..., \"speed\": ...}}");
    auto dict = base->camera->dictionary();
    for (auto it = objs.begin(); it != objs.end(); ++it) {
      const std::string op = "objects." + it.key();
      ObjectRanges r;
      r.name = it.key();
      r.index = -1;
      for (auto& o : base->objects)
        if (o.name == r.name) r.index = o.index;
      if (r.index < 0) fail(file, op, "no object named \"" + r.name + "\" in " + s.scene);
      if (!base->resolved["objects"][r.index].contains("placement"))
        fail(file, op, "the base scene's object has no placement (the spec varies placement.s and .m)");
      Params orp(it.value(), file, op);
      if (orp.has("s")) r.s = parse_distribution(orp.get_json("s"), file, op + ".s");
      if (orp.has("speed")) r.speed = parse_number_distribution(orp.get_json("speed"), file, op + ".speed");
      if (orp.has("direction_deg")) r.direction_deg = parse_number_distribution(orp.get_json("direction_deg"), file, op + ".direction_deg");
      if (orp.has("raster")) {
        const json& ra = orp.get_json("raster");
        if (!ra.is_array() || ra.size() != 2) orp.fail("raster", "expected [x, y], each a value or a distribution");
        r.raster_x = parse_distribution(ra[0], file, op + ".raster[0]");
        r.raster_y = parse_distribution(ra[1], file, op + ".raster[1]");
      }
      orp.check_unused();
      if (r.direction_deg && !r.speed) fail(file, op + ".direction_deg", "needs speed");
      if (s.strict_placement) {
        if (!dict || !(dict->w > 0)) fail(file, "strict_placement", "needs a focus_sweep camera in the base scene");
        if (r.s && r.s->max_abs() > 0.5 * dict->S + 1e-12)
          fail(file, op + ".s", "reaches |s| = " + std::to_string(r.s->max_abs()) + ", outside the sweep's S/2 = " + std::to_string(0.5 * dict->S));
        if (r.speed && r.speed->max_abs() > 0.5 * dict->M_bowl + 1e-9)
          fail(file, op + ".speed", "reaches " + std::to_string(r.speed->max_abs()) + " px/s, outside M/2 = " + std::to_string(0.5 * dict->M_bowl));
      }
      s.objects.push_back(std::move(r));
    }
  }
  p.check_unused();
  // Every item must resolve before anything is rendered (on a cluster a bad item would only fail
  // hours later): item 0, and items whose draws all sit at one point of their ranges, at the low
  // end, the high end and through every choice of the longest choice list. A failure that only a
  // combination of values inside the ranges causes is not caught here; render reports it per item.
  if (s.resolution && !s.pixel_pitch)
    fail(file, "resolution", "needs a base camera with sensor_width (the pixel pitch is kept)");
  std::set<std::vector<std::string>> loaded;  // the extreme items of a spec with few draws coincide
  auto must_load = [&](const PlannedItem& item, const std::string& what) {
    std::vector<std::string> all = s.set;
    all.insert(all.end(), item.overrides.begin(), item.overrides.end());
    // (sampler.seed differs per item and does not decide whether a scene loads.)
    std::vector<std::string> key;
    for (const auto& o : all)
      if (o.rfind("sampler.seed=", 0) != 0) key.push_back(o);
    if (!loaded.insert(key).second) return;
    try {
      load_scene(s.scene, all);
    } catch (const InputError& e) {
      throw InputError(file + ": " + what + " does not load: " + e.what());
    }
  };
  must_load(plan_item(s, 0, 1), "item 0");
  size_t choices = 1;
  auto count_choices = [&](const std::optional<Distribution>& d) {
    if (d && d->kind == Distribution::Kind::Choice) choices = std::max(choices, d->choices.size());
  };
  count_choices(s.spp), count_choices(s.resolution), count_choices(s.bokeh), count_choices(s.noise_sigma), count_choices(s.poisson_photons);
  for (const auto& o : s.objects) count_choices(o.s), count_choices(o.speed), count_choices(o.direction_deg), count_choices(o.raster_x), count_choices(o.raster_y);
  for (const auto& [path, d] : s.vary) count_choices(d);
  std::vector<double> points = {0.0, 1.0 - 0x1p-53};
  for (size_t i = 0; i < std::min<size_t>(choices, 8); ++i) points.push_back((double(i) + 0.5) / double(std::min<size_t>(choices, 8)));
  for (double u : points) {
    std::ostringstream what;
    what << "the item with every draw at u = " << (u == 1.0 - 0x1p-53 ? std::string("1") : std::to_string(u).substr(0, 5))
         << " of its range";
    must_load(plan_item_at(s, 0, 1, u), what.str());
  }
  return s;
}

json PlannedItem::to_json() const {
  return {{"id", id}, {"seed", seed}, {"shard", shard}, {"overrides", overrides}, {"noise", noise}};
}

PlannedItem plan_item(const DatasetSpec& s, int64_t id, int shards) { return plan_item_at(s, id, shards, -1); }

PlannedItem plan_item_at(const DatasetSpec& s, int64_t id, int shards, double fixed_u) {
  PlannedItem it;
  it.id = id;
  it.seed = item_seed(s.root_seed, uint64_t(id));
  it.shard = int(id % shards);
  uint64_t k = 0;
  auto draw = [&](const Distribution& d) { return d.draw(fixed_u >= 0 ? fixed_u : item_uniform(it.seed, k++)); };
  if (s.spp) {
    json v = draw(*s.spp);
    it.overrides.push_back("sampler.spp=" + value_text(v));
  }
  if (s.resolution) {
    json r = draw(*s.resolution);
    it.overrides.push_back("film.resolution=" + r.dump());
    if (r.is_array() && !r.empty() && r[0].is_number())
      it.overrides.push_back("camera.sensor_width=" + json(s.pixel_pitch * r[0].get<double>()).dump());
  }
  if (s.bokeh) {
    json b = draw(*s.bokeh);
    it.overrides.push_back(b.is_string() ? "camera.bokeh.type=" + b.get<std::string>() : "camera.bokeh=" + b.dump());
  }
  for (const ObjectRanges& o : s.objects) {
    const std::string base = "objects[" + std::to_string(o.index) + "].placement.";
    if (o.s) it.overrides.push_back(base + "s=" + draw(*o.s).dump());
    if (o.speed) {
      double v = draw(*o.speed).get<double>();
      double deg = o.direction_deg ? draw(*o.direction_deg).get<double>() : 0.0;
      const double rad = deg * 3.14159265358979323846 / 180;
      it.overrides.push_back(base + "m=" + json::array({v * std::cos(rad), v * std::sin(rad)}).dump());
    }
    if (o.raster_x) {
      json x = draw(*o.raster_x), y = draw(*o.raster_y);
      it.overrides.push_back(base + "raster=" + json::array({x, y}).dump());
    }
  }
  for (const auto& [path, d] : s.vary) it.overrides.push_back(path + "=" + value_text(draw(d)));
  it.noise = {{"gaussian_sigma", draw(s.noise_sigma)}, {"poisson_photons", s.poisson_photons ? draw(*s.poisson_photons) : json(nullptr)},
              {"seed", it.seed + 1}};
  it.overrides.push_back("sampler.seed=" + std::to_string(it.seed));
  return it;
}

}  // namespace sweep::study
