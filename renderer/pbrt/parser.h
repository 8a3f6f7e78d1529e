// pbrt-v4 scene files as a flat list of directives (pbrt-v4 src/pbrt/parser.cpp, parse(), read for
// the grammar): a directive is a bare word, its fixed arguments (numbers, a quoted name, or for
// Transform/ConcatTransform a bracketed array), then for the directives that take one a parameter
// list: pairs of a quoted "type name" declaration and a value (one token or a [ ] array).
//
// Include and Import are expanded in place. Their paths are relative to the including file (as
// issue #14 states; pbrt-v4 itself resolves against the first file's folder, which agrees for a
// scene whose includes sit beside it), a file may not include itself directly or indirectly, the
// depth is limited (kMaxIncludeDepth) and so are the number of files and the bytes read in all.
// Every file goes through read_text_input (regular files only, size-bounded). Errors are one line,
// "file:line:col: message".
#pragma once
#include <string>
#include <vector>

#include "renderer/pbrt/lexer.h"

namespace sweep::pbrt {

constexpr int kMaxIncludeDepth = 16;
constexpr int kMaxIncludedFiles = 1000;
constexpr size_t kMaxTotalBytes = size_t(256) << 20;
constexpr size_t kMaxDirectives = size_t(10) << 20;

// One typed parameter: "float fov" [ 45 ]. Exactly one of the value lists is filled, by the type:
// integer and float-like types fill `nums`, string and texture `strs`, bool `bools`; spectrum
// holds numbers (wavelength, value pairs) or one string (a named spectrum or a file).
struct Param {
  std::string type, name;
  std::vector<double> nums;
  std::vector<std::string> strs;
  std::vector<bool> bools;
  Loc loc;
};

struct Directive {
  std::string name;                // "Shape", "Translate", ...
  Loc loc;
  std::vector<double> nums;        // numeric arguments (Translate 1 2 3, Transform [16])
  std::vector<std::string> strs;   // quoted arguments (Shape "sphere", Texture "n" "spectrum" "imagemap")
  std::vector<Param> params;
  std::string folder;              // of the file it came from: where its relative paths resolve
};

// The file and everything it includes.
std::vector<Directive> parse_file(const std::string& path);
// Text in memory (tests); `file` names it in messages and is the base for includes.
std::vector<Directive> parse_text(const std::string& text, const std::string& file);

}  // namespace sweep::pbrt
