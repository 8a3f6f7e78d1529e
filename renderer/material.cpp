#include "renderer/material.h"

#include "renderer/plugin.h"

namespace sweep {

MaterialPtr make_material(Params& p) { return make_plugin<MaterialRegistry>(p, "material", std::nullopt); }

}  // namespace sweep
