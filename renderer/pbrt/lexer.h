// The tokens of pbrt-v4's scene format (pbrt-v4 src/pbrt/parser.cpp, Tokenizer, read for the rules,
// not copied): whitespace separates; '#' starts a comment to the end of the line; '[' and ']' are
// tokens of their own; a string is double-quoted on one line with the escapes \b \f \n \r \t \\ \'
// \" (any other escape, a newline or the end of the file inside a string is an error); anything
// else runs to the next whitespace, quote, bracket or '#' and is a bare word (a directive name, a
// number, true/false). Every token carries its file:line:col (columns count bytes from 1).
#pragma once
#include <string>
#include <string_view>

namespace sweep::pbrt {

struct Loc {
  std::string file;
  int line = 1, col = 1;
  std::string str() const { return file + ":" + std::to_string(line) + ":" + std::to_string(col); }
};

// One line: "file:line:col: message" (an InputError, exit 2).
[[noreturn]] void fail_at(const Loc& at, const std::string& message);

enum class TokenKind { Word, String, LBracket, RBracket, End };

struct Token {
  TokenKind kind = TokenKind::End;
  std::string text;  // a word as written; a string unescaped, without its quotes
  Loc loc;
};

class Lexer {
 public:
  // `text` must outlive the lexer.
  Lexer(std::string_view text, std::string file) : text_(text) { at_.file = std::move(file); }
  Token next();
  Token peek();

 private:
  void skip_space_and_comments();
  char advance();
  std::string_view text_;
  size_t pos_ = 0;
  Loc at_;
  bool have_peek_ = false;
  Token peeked_;
};

// A number token as pbrt reads it, or an error at `t` ("expected a number", "out of range": 1e400
// is refused rather than read as infinity).
double parse_number(const Token& t);
// A token's text cut to 40 characters for messages.
std::string shown(const std::string& s);

}  // namespace sweep::pbrt
