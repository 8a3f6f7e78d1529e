// Building a plugin from its scene-file object: look the "type" up in the registry, construct it,
// and reject any key it did not read. Shared by cameras, bokehs, integrators and materials.
#pragma once
#include <optional>
#include <string>

#include "renderer/params.h"

namespace sweep {

template <class Registry, class... Extra>
auto make_plugin(Params& p, const std::string& kind, std::optional<std::string> default_type, Extra&&... extra) {
  std::string type = p.get_string("type", std::move(default_type));
  auto* factory = Registry::instance().find(type);
  if (!factory) p.fail("type", "unknown " + kind + " \"" + type + "\": expected one of " + Registry::instance().joined_names());
  auto plugin = (*factory)(p, std::forward<Extra>(extra)...);
  p.check_unused();
  return plugin;
}

}  // namespace sweep
