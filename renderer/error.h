// Error kinds and the exit codes the CLI maps them to: bad input (2) names the file and the JSON
// path; anything else is an internal failure (1).
#pragma once
#include <stdexcept>
#include <string>

namespace sweep {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

// A problem with what the user gave us: a scene file, a flag, an image. The message is one line.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file: path: message" with the empty parts left out.
std::string located(const std::string& file, const std::string& path, const std::string& message);

// `s` as one printable line: control characters and bytes that are not valid UTF-8 escaped as
// \n, \r, \t or \xNN (what the CLI prints and the Python module raises).
std::string printable_line(const std::string& s);

}  // namespace sweep
