// pbrt-v4 directives → one Sweep JSON scene (scenes/README.md), which the ordinary loader then
// validates: the importer never builds renderer objects itself. The subset and each mapping are in
// docs/pbrt-import.md; everything met is recorded in the report (translated, approximated, ignored).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "renderer/pbrt/parser.h"
#include "renderer/pbrt/report.h"

namespace sweep::pbrt {

struct ImportOptions {
  // Folder the JSON's file paths (textures, environment maps) are written relative to; "" writes
  // them absolute.
  std::string out_folder;
  bool strict = false;  // refuse anything approximated or ignored
  std::string file_for_messages;  // names an empty scene in its error (import_pbrt sets it)
  // RGB reflectances and emitters get pbrt-v4's interpolated 64³ table ("upsampling":
  // "pbrt_table") instead of Sweep's exact fit: pbrt's spectra (`--pbrt-colors`).
  bool pbrt_colors = false;
};

struct ImportResult {
  nlohmann::json scene;
  std::vector<ReportRow> report;
};

ImportResult translate(const std::vector<Directive>& directives, const ImportOptions& opts);
// parse_file + translate (+ refuse_inexact under strict).
ImportResult import_pbrt(const std::string& path, const ImportOptions& opts);
// Whether a path names a pbrt scene (ends in .pbrt), for commands that take either kind.
bool is_pbrt_path(const std::string& path);

}  // namespace sweep::pbrt
