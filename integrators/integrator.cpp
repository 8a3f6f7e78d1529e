#include "integrators/integrator.h"

namespace sweep {

std::unique_ptr<Integrator> make_integrator(Params& p) {
  std::string type = p.get_string("type", "path");
  auto* f = IntegratorRegistry::instance().find(type);
  if (!f) p.fail("type", "unknown integrator \"" + type + "\": expected one of " + IntegratorRegistry::instance().joined_names());
  auto i = (*f)(p);
  p.check_unused();
  return i;
}

}  // namespace sweep
