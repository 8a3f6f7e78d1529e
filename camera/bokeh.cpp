#include "camera/bokeh.h"

#include "camera/cli_numbers.h"
#include "renderer/plugin.h"

namespace sweep {

std::unique_ptr<Bokeh> make_bokeh(Params& p) { return make_plugin<BokehRegistry>(p, "bokeh", "disc"); }

std::unique_ptr<Bokeh> make_bokeh_from_spec(const std::string& spec) {
  // The part after ':' is the bokeh's one main parameter; numbers must parse whole.
  auto colon = spec.find(':');
  std::string type = spec.substr(0, colon);
  json j = {{"type", type}};
  if (colon != std::string::npos) {
    std::string arg = spec.substr(colon + 1);
    // Strict whole-text parsing (camera/cli_numbers.h); the plugin checks the ranges.
    if (type == "clipped_bowl") j["alpha"] = parse_finite("--bokeh " + type + ":", arg);
    else if (type == "polygon") j["blades"] = parse_int("--bokeh " + type + ":", arg);
    else if (type == "image") j["file"] = arg;
    else throw InputError("--bokeh " + spec + ": bokeh \"" + type + "\" takes no parameter");
  }
  Params p(j, "", "--bokeh");
  return make_bokeh(p);
}

}  // namespace sweep
