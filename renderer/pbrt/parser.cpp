#include "renderer/pbrt/parser.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "renderer/error.h"
#include "renderer/input_file.h"

namespace sweep::pbrt {
namespace {

namespace fs = std::filesystem;

// The argument shapes of every directive pbrt-v4 knows: how many numbers, how many quoted names,
// and whether a parameter list follows.
struct Shape {
  int nums = 0;      // fixed count of numbers; -1: Transform/ConcatTransform (16, bracketed or not)
  int strs = 0;      // quoted arguments; -2: one or two (MediumInterface)
  bool params = false;
  bool word = false; // one bare word (ActiveTransform StartTime|EndTime|All)
};

const std::map<std::string, Shape>& directive_shapes() {
  static const std::map<std::string, Shape> m = {
      {"AttributeBegin", {}}, {"AttributeEnd", {}}, {"TransformBegin", {}}, {"TransformEnd", {}},
      {"Attribute", {0, 1, true}}, {"ActiveTransform", {0, 0, false, true}},
      {"AreaLightSource", {0, 1, true}}, {"Accelerator", {0, 1, true}}, {"Camera", {0, 1, true}},
      {"ConcatTransform", {-1, 0}}, {"CoordinateSystem", {0, 1}}, {"CoordSysTransform", {0, 1}},
      {"ColorSpace", {0, 1}}, {"Film", {0, 1, true}}, {"Identity", {}}, {"Include", {0, 1}},
      {"Import", {0, 1}}, {"Integrator", {0, 1, true}}, {"LightSource", {0, 1, true}},
      {"LookAt", {9, 0}}, {"MakeNamedMaterial", {0, 1, true}}, {"MakeNamedMedium", {0, 1, true}},
      {"Material", {0, 1, true}}, {"MediumInterface", {0, -2}}, {"NamedMaterial", {0, 1}},
      {"ObjectBegin", {0, 1}}, {"ObjectEnd", {}}, {"ObjectInstance", {0, 1}}, {"Option", {0, 0, true}},
      {"PixelFilter", {0, 1, true}}, {"ReverseOrientation", {}}, {"Rotate", {4, 0}},
      {"Shape", {0, 1, true}}, {"Sampler", {0, 1, true}}, {"Scale", {3, 0}},
      {"TransformTimes", {2, 0}}, {"Texture", {0, 3, true}}, {"Translate", {3, 0}},
      {"Transform", {-1, 0}}, {"WorldBegin", {}}, {"WorldEnd", {}},
  };
  return m;
}

enum class ValueKind { Number, Integer, String, Bool, Spectrum };

// Parameter types pbrt-v4 accepts ("point", "vector", "normal" and "color" are its older names) and
// how many numbers one value has.
bool param_type(const std::string& t, ValueKind& kind, int& arity) {
  static const std::map<std::string, std::pair<ValueKind, int>> m = {
      {"integer", {ValueKind::Integer, 1}}, {"float", {ValueKind::Number, 1}},
      {"point2", {ValueKind::Number, 2}},   {"vector2", {ValueKind::Number, 2}},
      {"point3", {ValueKind::Number, 3}},   {"vector3", {ValueKind::Number, 3}},
      {"point", {ValueKind::Number, 3}},    {"vector", {ValueKind::Number, 3}},
      {"normal", {ValueKind::Number, 3}},   {"normal3", {ValueKind::Number, 3}},
      {"rgb", {ValueKind::Number, 3}},      {"color", {ValueKind::Number, 3}},
      {"blackbody", {ValueKind::Number, 1}}, {"spectrum", {ValueKind::Spectrum, 2}},
      {"string", {ValueKind::String, 1}},   {"texture", {ValueKind::String, 1}},
      {"bool", {ValueKind::Bool, 1}},
  };
  auto it = m.find(t);
  if (it == m.end()) return false;
  kind = it->second.first;
  arity = it->second.second;
  return true;
}

std::string describe(const Token& t) {
  switch (t.kind) {
    case TokenKind::End: return "the end of the file";
    case TokenKind::String: {
      std::string r(1, '"');  // appends: GCC 12's -Wrestrict misreads operator+ here (PR 105329)
      r.append(shown(t.text));
      r.push_back('"');
      return r;
    }
    default: return shown(t.text);
  }
}

class Parser {
 public:
  std::vector<Directive> out;

  void file(const std::string& path, const Loc* from, int depth) {
    if (depth > kMaxIncludeDepth) fail_at(*from, "includes nested deeper than " + std::to_string(kMaxIncludeDepth));
    if (++files_ > kMaxIncludedFiles) fail_at(*from, "more than " + std::to_string(kMaxIncludedFiles) + " included files");
    std::error_code ec;
    fs::path canon = fs::weakly_canonical(fs::path(path), ec);
    std::string key = ec ? path : canon.string();
    if (active_.count(key)) fail_at(*from, "\"" + path + "\" includes itself");
    std::string text;
    try {
      text = read_text_input(path, "pbrt scene file");
    } catch (const InputError& e) {
      if (from) fail_at(*from, e.what());
      throw;
    }
    bytes_ += text.size();
    if (bytes_ > kMaxTotalBytes) fail_at(from ? *from : Loc{path}, "more than " + std::to_string(kMaxTotalBytes >> 20) + " MiB of scene files in all");
    active_.insert(key);
    body(text, path, depth);
    active_.erase(key);
  }

  void body(const std::string& text, const std::string& path, int depth) {
    Lexer lx(text, path);
    std::string folder = fs::path(path).parent_path().string();
    for (;;) {
      Token t = lx.next();
      if (t.kind == TokenKind::End) return;
      if (t.kind != TokenKind::Word) fail_at(t.loc, "expected a directive, got " + describe(t));
      auto it = directive_shapes().find(t.text);
      if (it == directive_shapes().end()) fail_at(t.loc, "unknown directive " + shown(t.text));
      const Shape& sh = it->second;
      Directive d;
      d.name = t.text;
      d.loc = t.loc;
      d.folder = folder;
      if (sh.nums > 0) {
        for (int i = 0; i < sh.nums; ++i) d.nums.push_back(parse_number(lx.next()));
      } else if (sh.nums == -1) {
        bool bracket = lx.peek().kind == TokenKind::LBracket;
        if (bracket) lx.next();
        for (int i = 0; i < 16; ++i) d.nums.push_back(parse_number(lx.next()));
        if (bracket) {
          Token c = lx.next();
          if (c.kind != TokenKind::RBracket) fail_at(c.loc, d.name + " takes 16 numbers, then ']'");
        }
      }
      if (sh.word) {
        Token w = lx.next();
        if (w.kind != TokenKind::Word) fail_at(w.loc, d.name + " expects StartTime, EndTime or All, got " + describe(w));
        d.strs.push_back(w.text);
      }
      int want = sh.strs == -2 ? 1 : sh.strs;
      for (int i = 0; i < want; ++i) {
        Token s = lx.next();
        if (s.kind != TokenKind::String) fail_at(s.loc, d.name + " expects a quoted string, got " + describe(s));
        d.strs.push_back(s.text);
      }
      if (sh.strs == -2 && lx.peek().kind == TokenKind::String) d.strs.push_back(lx.next().text);
      if (sh.params) params(lx, d);
      if (d.name == "Option" && d.params.size() != 1) fail_at(d.loc, "Option takes one parameter");
      if (d.name == "Include" || d.name == "Import") {
        fs::path inc(d.strs[0]);
        if (inc.empty()) fail_at(d.loc, d.name + " of an empty path");
        if (inc.is_relative()) inc = fs::path(folder) / inc;
        file(inc.string(), &d.loc, depth + 1);
        continue;
      }
      if (out.size() >= kMaxDirectives) fail_at(d.loc, "more than " + std::to_string(kMaxDirectives) + " directives");
      out.push_back(std::move(d));
    }
  }

 private:
  void params(Lexer& lx, Directive& d) {
    while (lx.peek().kind == TokenKind::String) {
      Token decl = lx.next();
      Param p;
      p.loc = decl.loc;
      // "type name", separated by spaces or tabs, nothing more.
      std::vector<std::string> words;
      std::string cur;
      for (char c : decl.text + " ") {
        if (c == ' ' || c == '\t') {
          if (!cur.empty()) words.push_back(cur);
          cur.clear();
        } else {
          cur += c;
        }
      }
      if (words.size() != 2) fail_at(decl.loc, "expected a parameter declaration \"type name\", got \"" + shown(decl.text) + "\"");
      p.type = words[0];
      p.name = words[1];
      ValueKind kind;
      int arity;
      if (!param_type(p.type, kind, arity)) fail_at(decl.loc, "unknown parameter type \"" + shown(p.type) + "\"");
      std::vector<Token> vals;
      Token v = lx.next();
      if (v.kind == TokenKind::LBracket) {
        for (;;) {
          Token e = lx.next();
          if (e.kind == TokenKind::RBracket) break;
          if (e.kind == TokenKind::End) fail_at(v.loc, "unterminated '['");
          if (e.kind == TokenKind::LBracket) fail_at(e.loc, "'[' inside an array");
          vals.push_back(std::move(e));
        }
      } else if (v.kind == TokenKind::Word || v.kind == TokenKind::String) {
        vals.push_back(std::move(v));
      } else {
        fail_at(v.loc, "expected a value for \"" + decl.text + "\", got " + describe(v));
      }
      if (vals.empty()) fail_at(v.loc, "empty value for \"" + decl.text + "\"");
      bool strings = vals[0].kind == TokenKind::String;
      for (const Token& e : vals)
        if ((e.kind == TokenKind::String) != strings && !(kind == ValueKind::Bool))
          fail_at(e.loc, "mixed strings and numbers in \"" + decl.text + "\"");
      switch (kind) {
        case ValueKind::String:
          for (const Token& e : vals) {
            if (e.kind != TokenKind::String) fail_at(e.loc, "expected a quoted string for \"" + decl.text + "\"");
            p.strs.push_back(e.text);
          }
          break;
        case ValueKind::Bool:
          for (const Token& e : vals) {
            if (e.text != "true" && e.text != "false") fail_at(e.loc, "expected true or false for \"" + decl.text + "\", got " + describe(e));
            p.bools.push_back(e.text == "true");
          }
          break;
        case ValueKind::Spectrum:
          if (strings) {
            if (vals.size() != 1) fail_at(vals[1].loc, "a spectrum takes one name or file");
            p.strs.push_back(vals[0].text);
            break;
          }
          [[fallthrough]];
        case ValueKind::Number:
        case ValueKind::Integer:
          if (strings) fail_at(vals[0].loc, "expected numbers for \"" + decl.text + "\", got a string");
          p.nums.reserve(vals.size());
          for (const Token& e : vals) {
            double x = parse_number(e);
            if (kind == ValueKind::Integer && (x != std::floor(x) || std::fabs(x) > 2147483647.0))
              fail_at(e.loc, "expected an integer for \"" + decl.text + "\", got " + e.text);
            p.nums.push_back(x);
          }
          if (p.nums.size() % size_t(arity) != 0)
            fail_at(p.loc, "\"" + decl.text + "\" needs a multiple of " + std::to_string(arity) + " values, got " + std::to_string(p.nums.size()));
          break;
      }
      for (const Param& q : d.params)
        if (q.name == p.name) fail_at(p.loc, "parameter \"" + p.name + "\" given twice");
      d.params.push_back(std::move(p));
    }
  }

  std::set<std::string> active_;
  int files_ = 0;
  size_t bytes_ = 0;
};

}  // namespace

std::vector<Directive> parse_file(const std::string& path) {
  Parser p;
  p.file(path, nullptr, 0);
  return std::move(p.out);
}

std::vector<Directive> parse_text(const std::string& text, const std::string& file) {
  Parser p;
  p.body(text, file, 0);
  return std::move(p.out);
}

}  // namespace sweep::pbrt
