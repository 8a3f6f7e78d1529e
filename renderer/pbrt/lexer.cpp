#include "renderer/pbrt/lexer.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "renderer/error.h"

namespace sweep::pbrt {

namespace {
// Well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
bool valid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  for (size_t i = 0; i < n;) {
    unsigned c = p[i];
    size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + len > n) return false;
    unsigned cp = len == 1 ? c : len == 2 ? (c & 0x1F) : len == 3 ? (c & 0x0F) : (c & 0x07);
    for (size_t k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    const unsigned min[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}
}  // namespace

void fail_at(const Loc& at, const std::string& message) { throw InputError(at.str() + ": " + message); }

char Lexer::advance() {
  char c = text_[pos_++];
  if (c == '\n') {
    ++at_.line;
    at_.col = 1;
  } else {
    ++at_.col;
  }
  return c;
}

void Lexer::skip_space_and_comments() {
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
      advance();
    } else if (c == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') advance();
    } else {
      return;
    }
  }
}

Token Lexer::peek() {
  if (!have_peek_) {
    peeked_ = next();
    have_peek_ = true;
  }
  return peeked_;
}

Token Lexer::next() {
  if (have_peek_) {
    have_peek_ = false;
    return std::move(peeked_);
  }
  skip_space_and_comments();
  Token t;
  t.loc = at_;
  if (pos_ >= text_.size()) return t;  // End
  char c = text_[pos_];
  if (c == '[' || c == ']') {
    advance();
    t.kind = c == '[' ? TokenKind::LBracket : TokenKind::RBracket;
    t.text = std::string(1, c);
    return t;
  }
  if (c == '"') {
    advance();
    t.kind = TokenKind::String;
    for (;;) {
      if (pos_ >= text_.size()) fail_at(t.loc, "unterminated string");
      Loc here = at_;
      char s = advance();
      if (s == '"') break;
      if (s == '\n') fail_at(t.loc, "newline inside a string");
      if (s == '\\') {
        if (pos_ >= text_.size()) fail_at(t.loc, "unterminated string");
        char e = advance();
        switch (e) {
          case 'b': s = '\b'; break;
          case 'f': s = '\f'; break;
          case 'n': s = '\n'; break;
          case 'r': s = '\r'; break;
          case 't': s = '\t'; break;
          case '\\': s = '\\'; break;
          case '\'': s = '\''; break;
          case '"': s = '"'; break;
          default: fail_at(here, std::string("unknown escape sequence \\") + (e >= 32 && e < 127 ? std::string(1, e) : "?"));
        }
      }
      t.text += s;
    }
    // Strings become JSON strings (file names, material names), which must be UTF-8.
    if (!valid_utf8(t.text)) fail_at(t.loc, "a string that is not valid UTF-8");
    return t;
  }
  t.kind = TokenKind::Word;
  while (pos_ < text_.size()) {
    char w = text_[pos_];
    if (w == ' ' || w == '\t' || w == '\n' || w == '\r' || w == '\f' || w == '\v' || w == '"' || w == '[' ||
        w == ']' || w == '#')
      break;
    t.text += advance();
  }
  return t;
}

// A token as quoted in a message: at most 40 characters, so a hostile token cannot make a message
// megabytes long.
// (Built by appends: GCC 12's -Wrestrict misreads operator+ chains here, PR 105329.)
std::string shown(const std::string& s) {
  if (s.size() <= 40) return s;
  std::string r = s.substr(0, 37);
  r.append("...");
  return r;
}

namespace {
std::string quoted(const std::string& s) {
  std::string r(1, '"');
  r.append(shown(s));
  r.push_back('"');
  return r;
}
}  // namespace

double parse_number(const Token& t) {
  if (t.kind != TokenKind::Word || t.text.empty()) fail_at(t.loc, "expected a number, got " + (t.kind == TokenKind::End ? std::string("the end of the file") : quoted(t.text)));
  const char* s = t.text.c_str();
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(s, &end);
  if (end != s + t.text.size()) fail_at(t.loc, "expected a number, got " + quoted(t.text));
  // strtod accepts "inf" and "nan" and returns HUGE_VAL for 1e400: none is a scene value.
  if (!std::isfinite(v) || (errno == ERANGE && std::fabs(v) > 1)) fail_at(t.loc, "number " + shown(t.text) + " out of range");
  return v;
}

}  // namespace sweep::pbrt
