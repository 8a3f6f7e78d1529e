#include "renderer/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "renderer/error.h"

namespace sweep {

std::string input_file_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno == ENOENT || errno == ENOTDIR ? "file not found" : std::strerror(errno);
  if (S_ISDIR(st.st_mode)) return "is a directory, not a file";
  if (!S_ISREG(st.st_mode)) return "not a regular file (a device, FIFO or socket)";
  if (st.st_size == 0) return "empty file (size 0)";
  return "";
}

std::string read_text_input(const std::string& path, const std::string& what, size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO with no writer returns at once instead of blocking, and the fstat
  // below then refuses it.
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open " + what + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path + ": " + what + " is not a regular file");
  }
  if (size_t(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(path + ": " + what + " of " + std::to_string(st.st_size) + " bytes: at most " +
                     std::to_string(max_bytes));
  }
  std::string text(size_t(st.st_size), '\0');
  size_t got = 0;
  while (got < text.size()) {
    ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // shrank while reading: parse what there is
    got += size_t(n);
  }
  ::close(fd);
  text.resize(got);
  return text;
}

int json_depth(const std::string& text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest && (deepest = depth) > limit) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

nlohmann::json parse_json_input(const std::string& text, const std::string& where) {
  if (json_depth(text, kMaxJsonDepth) > kMaxJsonDepth)
    throw InputError(where + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error (bad syntax) and out_of_range (a number beyond a double, 1e400). The library's
    // "[json.exception.KIND.ID] " prefix goes, and so does all but the start of a huge token it
    // quotes (a 200000-digit number stays a readable line).
    std::string msg = e.what();
    if (auto close = msg.find("] "); msg.rfind("[json.exception", 0) == 0 && close != std::string::npos) msg = msg.substr(close + 2);
    if (msg.size() > 200) msg = msg.substr(0, 197) + "...";
    throw InputError(where + ": invalid JSON: " + msg);
  }
}

}  // namespace sweep
