#include "renderer/material.h"

namespace sweep {

MaterialPtr make_material(Params& p) {
  std::string type = p.get_string("type");
  auto* f = MaterialRegistry::instance().find(type);
  if (!f) p.fail("type", "unknown material \"" + type + "\": expected one of " + MaterialRegistry::instance().joined_names());
  MaterialPtr m = (*f)(p);
  p.check_unused();
  return m;
}

}  // namespace sweep
