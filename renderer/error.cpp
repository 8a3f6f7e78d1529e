#include "renderer/error.h"

#include <cstdio>
#include <string_view>

namespace sweep {

std::string located(const std::string& file, const std::string& path, const std::string& message) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!path.empty()) out += path + ": ";
  return out + message;
}

// Every message is one line whatever it quotes: a key, a path or a value with a newline or other
// control character in it (JSON allows "\n" in a key; a file name may hold one) is shown escaped,
// as \n, \r, \t or \xNN; so is every byte that is not part of valid UTF-8 (a file's raw bytes,
// which the JSON parser quotes as it found them), while valid UTF-8 (µ, ², a user's file names)
// passes unchanged.
std::string printable_line(const std::string& s) {
  std::string out;
  auto hex = [&](unsigned char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", c);
    out += buf;
  };
  // The length of the valid UTF-8 sequence starting at s[i] (RFC 3629: no overlong forms, no
  // surrogates, nothing above U+10FFFF), or 0.
  auto utf8_length = [&](size_t i) -> size_t {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? (c <= 0xEF ? 3 : 0) : c >= 0xC2 && c <= 0xDF ? 2 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    const unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
    unsigned char lo = 0x80, hi = 0xBF;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
    if (c1 < lo || c1 > hi) return 0;
    for (size_t k = 2; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
    return n;
  };
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      if (size_t n = utf8_length(i)) {
        // NEL, LINE and PARAGRAPH SEPARATOR are line breaks to some readers (Python's splitlines).
        const std::string_view seq(s.data() + i, n);
        if (seq == "\xC2\x85" || seq == "\xE2\x80\xA8" || seq == "\xE2\x80\xA9")
          out += seq == "\xC2\x85" ? "\\u0085" : seq == "\xE2\x80\xA8" ? "\\u2028" : "\\u2029";
        else
          out.append(s, i, n);
        i += n;
      } else {
        hex(c);
        ++i;
      }
      continue;
    }
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) hex(c);
    else out += char(c);
    ++i;
  }
  return out;
}

}  // namespace sweep
