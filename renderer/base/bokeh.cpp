#include "renderer/base/bokeh.h"

#include <atomic>
#include <map>

#include "renderer/plugin.h"
#include "renderer/text_numbers.h"

namespace sweep {
namespace {

struct Spelling {
  std::string key;
  SpellingValue kind;
};
std::map<std::string, Spelling>& spellings() {
  static std::map<std::string, Spelling> m;
  return m;
}

}  // namespace

uint64_t Bokeh::next_instance_id() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

BokehSpelling::BokehSpelling(const std::string& type, const std::string& key, SpellingValue kind) {
  // Like a registration, a spelling never replaces another (a plugin must not change what
  // "polygon:6" means).
  if (spellings().count(type)) {
    registration_conflicts().push_back("the --bokeh spelling of \"" + type + "\"");
    return;
  }
  spellings()[type] = {key, kind};
}

std::unique_ptr<Bokeh> make_bokeh(Params& p) { return make_plugin<BokehRegistry>(p, "bokeh", "disc"); }

std::unique_ptr<Bokeh> make_bokeh_from_spec(const std::string& spec) {
  auto colon = spec.find(':');
  std::string type = spec.substr(0, colon);
  json j = {{"type", type}};
  if (colon != std::string::npos) {
    std::string arg = spec.substr(colon + 1), flag = "--bokeh " + type + ":";
    if (!BokehRegistry::instance().find(type))
      throw InputError("--bokeh " + spec + ": unknown bokeh \"" + type + "\": expected one of " +
                       BokehRegistry::instance().joined_names() + " (a plugin's bokeh needs --plugin)");
    auto it = spellings().find(type);
    if (it == spellings().end()) throw InputError("--bokeh " + spec + ": bokeh \"" + type + "\" takes no parameter");
    // Strict whole-text parsing (renderer/text_numbers.h); the plugin checks the ranges.
    const Spelling& sp = it->second;
    if (sp.kind == SpellingValue::Number) j[sp.key] = parse_finite(flag, arg);
    else if (sp.kind == SpellingValue::Integer) j[sp.key] = parse_int(flag, arg);
    else j[sp.key] = arg;
  }
  Params p(j, "", "--bokeh");
  return make_bokeh(p);
}

}  // namespace sweep
