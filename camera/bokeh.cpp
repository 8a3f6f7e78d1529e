#include "camera/bokeh.h"

namespace sweep {

std::unique_ptr<Bokeh> make_bokeh(Params& p) {
  std::string type = p.get_string("type", "disc");
  auto* f = BokehRegistry::instance().find(type);
  if (!f) p.fail("type", "unknown bokeh \"" + type + "\": expected one of " + BokehRegistry::instance().joined_names());
  auto b = (*f)(p);
  p.check_unused();
  return b;
}

std::unique_ptr<Bokeh> make_bokeh_from_spec(const std::string& spec) {
  // The part after ':' is the bokeh's one main parameter.
  auto colon = spec.find(':');
  std::string type = spec.substr(0, colon);
  json j = {{"type", type}};
  if (colon != std::string::npos) {
    std::string arg = spec.substr(colon + 1);
    if (type == "clipped_bowl") j["alpha"] = std::stod(arg);
    else if (type == "polygon") j["blades"] = std::stoi(arg);
    else if (type == "image") j["file"] = arg;
    else throw InputError("--bokeh " + spec + ": bokeh \"" + type + "\" takes no parameter");
  }
  Params p(j, "", "--bokeh");
  try {
    return make_bokeh(p);
  } catch (const std::invalid_argument&) {
    throw InputError("--bokeh " + spec + ": cannot parse the parameter");
  }
}

}  // namespace sweep
