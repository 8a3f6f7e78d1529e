#include "camera/bokeh.h"

#include "renderer/plugin.h"

#include <cmath>
#include <cstdlib>

namespace sweep {

std::unique_ptr<Bokeh> make_bokeh(Params& p) { return make_plugin<BokehRegistry>(p, "bokeh", "disc"); }

std::unique_ptr<Bokeh> make_bokeh_from_spec(const std::string& spec) {
  // The part after ':' is the bokeh's one main parameter; numbers must parse whole.
  auto colon = spec.find(':');
  std::string type = spec.substr(0, colon);
  json j = {{"type", type}};
  if (colon != std::string::npos) {
    std::string arg = spec.substr(colon + 1);
    auto number = [&]() {
      char* end = nullptr;
      double v = std::strtod(arg.c_str(), &end);
      if (arg.empty() || *end != '\0' || !std::isfinite(v)) throw InputError("--bokeh " + spec + ": cannot parse the parameter \"" + arg + "\"");
      return v;
    };
    if (type == "clipped_bowl") j["alpha"] = number();
    else if (type == "polygon") {
      double v = number();
      if (v != std::floor(v)) throw InputError("--bokeh " + spec + ": the blade count must be an integer");
      if (v < 3 || v > 1e6) throw InputError("--bokeh " + spec + ": the blade count must be in [3, 10^6]");
      j["blades"] = int(v);
    } else if (type == "image") j["file"] = arg;
    else throw InputError("--bokeh " + spec + ": bokeh \"" + type + "\" takes no parameter");
  }
  Params p(j, "", "--bokeh");
  return make_bokeh(p);
}

}  // namespace sweep
