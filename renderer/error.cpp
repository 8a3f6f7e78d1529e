#include "renderer/error.h"

namespace sweep {

std::string located(const std::string& file, const std::string& path, const std::string& message) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!path.empty()) out += path + ": ";
  return out + message;
}

}  // namespace sweep
