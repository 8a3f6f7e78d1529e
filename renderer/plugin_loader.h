// External plugins: shared libraries linked against Sweep::core (find_package(Sweep)) whose static
// registrations (cameras, bokehs, integrators, materials, textures, films) run when they load, into
// the same registries the built-in plugins use (examples/plugins/ has one, a ring bokeh).
//
// Where they come from: a scene's "plugins": ["path/to/libmy_bokeh.so", ...] (relative to the scene
// file), `--plugin FILE` on the command line, or by name: an entry without a '/' and not ending in
// ".so" is searched as lib<name>.so, then <name>.so, in each folder of SWEEP_PLUGIN_PATH
// (colon-separated). Loading the same file twice is a no-op.
//
// Errors (InputError, one line, naming `context`): a file that is missing or not a loadable
// library, a name found in no folder, a plugin that registers a name that already exists
// (Registry::add refuses to replace a registration and records the conflict), and one that brings
// another Sweep core with it (a plugin built for another version, whose plugin ABI differs: the
// minor version counts ABI changes while the major is 0).
#pragma once
#include <string>

namespace sweep {

// `base_dir` resolves relative paths ("" = the current folder); `context` prefixes messages, e.g.
// "scene.json: plugins[0]" or "--plugin".
void load_plugin(const std::string& name_or_path, const std::string& base_dir, const std::string& context);

}  // namespace sweep
