// Reading a text input (a scene file, an IOR table) as hostile input: the path must be a regular
// file (a FIFO, /dev/zero or /proc/kmsg would block or grow without bound), no larger than a
// stated limit, and JSON is refused past a nesting depth before the recursive parser sees it (a
// few hundred kilobytes of '[' would otherwise overflow the stack). Every failure is one
// InputError line naming the file.
#pragma once
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace sweep {

constexpr size_t kMaxTextInputBytes = size_t(64) << 20;  // 64 MiB: far above any scene file
constexpr size_t kMaxMeshInputBytes = size_t(1) << 30;  // 1 GiB of OBJ text: ~10^7 triangles
constexpr int kMaxJsonDepth = 64;                        // scenes nest about 6 deep

// Why `path` cannot be an input file that a library opens by name (OpenEXR, OpenImageIO), or ""
// if it can: it must exist, be a regular file (not a FIFO, device, socket or folder) and hold at
// least one byte. /proc's pseudo-files are "regular" with size 0, and one of them (/proc/kmsg)
// blocks its reader forever; no image is empty, so size 0 is refused outright. The one check for
// every binary input (Params::get_file, read_image).
std::string input_file_problem(const std::string& path);

// The whole file; `what` names it in messages ("scene file", "IOR table").
std::string read_text_input(const std::string& path, const std::string& what, size_t max_bytes = kMaxTextInputBytes);
// Parses JSON text, refusing nesting deeper than kMaxJsonDepth; `where` prefixes messages.
nlohmann::json parse_json_input(const std::string& text, const std::string& where);
// The deepest nesting of arrays and objects in `text` (strings skipped), stopping early past `limit`.
int json_depth(const std::string& text, int limit);

}  // namespace sweep
