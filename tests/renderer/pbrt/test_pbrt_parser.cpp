// The pbrt-v4 lexer and parser (renderer/pbrt/lexer.h, parser.h): tokens, strings and escapes,
// comments, arrays, typed parameters, includes, and errors that name file:line:col.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "renderer/error.h"
#include "renderer/pbrt/parser.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::pbrt;

namespace {

std::string error_of(const std::string& text, const std::string& file = "t.pbrt") {
  try {
    parse_text(text, file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("pbrt lexer: words, strings, brackets, comments and positions", "[pbrt]") {
  Lexer lx("Shape \"sphere\" # a comment [ \"x\"\n  [ 1 -2.5e1 ]\"a\\\"b\\\\c\\n\"", "f.pbrt");
  Token t = lx.next();
  CHECK((t.kind == TokenKind::Word && t.text == "Shape" && t.loc.line == 1 && t.loc.col == 1));
  t = lx.next();
  CHECK((t.kind == TokenKind::String && t.text == "sphere" && t.loc.col == 7));
  t = lx.next();
  CHECK((t.kind == TokenKind::LBracket && t.loc.line == 2 && t.loc.col == 3));
  t = lx.next();
  CHECK(parse_number(t) == 1);
  t = lx.next();
  CHECK(parse_number(t) == -25);
  CHECK(lx.next().kind == TokenKind::RBracket);
  t = lx.next();
  CHECK(t.kind == TokenKind::String);
  CHECK(t.text == "a\"b\\c\n");
  CHECK(lx.next().kind == TokenKind::End);
}

TEST_CASE("pbrt parser: typed parameters of every kind", "[pbrt]") {
  auto ds = parse_text(
      "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2]\n"
      "  \"normal N\" [0 0 1 0 0 1 0 0 1] \"point2 uv\" [0 0 1 0 0 1] \"float alpha\" 1\n"
      "Material \"diffuse\" \"rgb reflectance\" [.5 .25 1] \"texture bump\" \"t\" \"bool b\" true \"bool c\" \"false\"\n"
      "LightSource \"infinite\" \"blackbody L\" 5000 \"spectrum s\" [400 1 700 2] \"spectrum n\" \"metal-Au-eta\"\n"
      "Translate 1 2 3 Transform [1 0 0 0 0 1 0 0 0 0 1 0 4 5 6 1] ConcatTransform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n"
      "ActiveTransform StartTime Texture \"c\" \"spectrum\" \"checkerboard\" \"string s\" \"x y\"\n",
      "t.pbrt");
  REQUIRE(ds.size() == 8);
  CHECK(ds[0].strs == std::vector<std::string>{"trianglemesh"});
  REQUIRE(ds[0].params.size() == 5);
  CHECK(ds[0].params[0].type == "point3");
  CHECK(ds[0].params[0].nums.size() == 9);
  CHECK(ds[0].params[4].nums == std::vector<double>{1});  // a value without brackets
  CHECK(ds[1].params[0].nums == std::vector<double>{0.5, 0.25, 1});
  CHECK(ds[1].params[1].strs == std::vector<std::string>{"t"});
  CHECK(ds[1].params[2].bools == std::vector<bool>{true});
  CHECK(ds[1].params[3].bools == std::vector<bool>{false});
  CHECK(ds[2].params[1].nums.size() == 4);
  CHECK(ds[2].params[2].strs == std::vector<std::string>{"metal-Au-eta"});
  CHECK(ds[3].nums == std::vector<double>{1, 2, 3});
  CHECK(ds[4].nums.size() == 16);
  CHECK(ds[4].nums[12] == 4);
  CHECK(ds[5].nums.size() == 16);  // unbracketed
  CHECK(ds[6].strs == std::vector<std::string>{"StartTime"});
  CHECK(ds[7].strs == std::vector<std::string>{"c", "spectrum", "checkerboard"});
  CHECK(ds[7].params[0].strs == std::vector<std::string>{"x y"});
}

TEST_CASE("pbrt parser: errors are one line with file, line and column", "[pbrt]") {
  CHECK(error_of("WorldBegin\n  Shap \"sphere\"") == "t.pbrt:2:3: unknown directive Shap");
  CHECK(error_of("Shape \"sphere\" \"floot radius\" 1") == "t.pbrt:1:16: unknown parameter type \"floot\"");
  CHECK(error_of("Shape \"sphere\" \"float radius\" [ 1") == "t.pbrt:1:31: unterminated '['");
  CHECK(error_of("Shape \"sph") == "t.pbrt:1:7: unterminated string");
  CHECK(error_of("Shape \"a\\qb\"") == "t.pbrt:1:9: unknown escape sequence \\q");
  CHECK(error_of("Translate 1 2 1e400") == "t.pbrt:1:15: number 1e400 out of range");
  CHECK(error_of("Translate 1 2 nan") == "t.pbrt:1:15: number nan out of range");
  CHECK(error_of("Translate 1 x 3") == "t.pbrt:1:13: expected a number, got \"x\"");
  CHECK(error_of("Translate 1 2") == "t.pbrt:1:14: expected a number, got the end of the file");
  CHECK(error_of("Shape \"trianglemesh\" \"integer indices\" [0 1.5 2]") == "t.pbrt:1:43: expected an integer for \"integer indices\", got 1.5");
  CHECK(error_of("Shape \"trianglemesh\" \"point3 P\" [0 0 0 1]") == "t.pbrt:1:22: \"point3 P\" needs a multiple of 3 values, got 4");
  CHECK(error_of("Shape \"s\" \"float r\" 1 \"float r\" 2") == "t.pbrt:1:23: parameter \"r\" given twice");
  CHECK(error_of("Shape \"s\" \"radius\" 1") == "t.pbrt:1:11: expected a parameter declaration \"type name\", got \"radius\"");
  CHECK(error_of("Shape \"s\" \"bool b\" maybe") == "t.pbrt:1:20: expected true or false for \"bool b\", got maybe");
  CHECK(error_of("Shape \"s\" \"float r\" [1 [2]]") == "t.pbrt:1:24: '[' inside an array");
  CHECK(error_of("ActiveTransform \"All\"") == "t.pbrt:1:17: ActiveTransform expects StartTime, EndTime or All, got \"All\"");
  // Strings become JSON strings: bytes that are not UTF-8 (found by fuzz_pbrt: the JSON writer threw
  // past the one-line errors) are refused where they are; well-formed UTF-8 passes.
  CHECK(error_of("Texture \"t\" \"spectrum\" \"imagemap\" \"string filename\" \"a\x82.png\"") ==
        "t.pbrt:1:53: a string that is not valid UTF-8");
  CHECK(error_of("Shape \"\xc0\xaf\"") == "t.pbrt:1:7: a string that is not valid UTF-8");      // overlong '/'
  CHECK(error_of("Shape \"\xed\xa0\x80\"") == "t.pbrt:1:7: a string that is not valid UTF-8");  // a surrogate
  CHECK(error_of("Shape \"caf\xc3\xa9\"").find("UTF-8") == std::string::npos);
}

TEST_CASE("pbrt parser: Include and Import relative to the including file, with cycles and depth refused", "[pbrt]") {
  namespace fs = std::filesystem;
  std::string dir = test::temp_dir("pbrt_include");
  fs::create_directories(dir + "/sub");
  std::ofstream(dir + "/main.pbrt") << "Translate 1 0 0\nInclude \"sub/a.pbrt\"\nScale 2 2 2\n";
  std::ofstream(dir + "/sub/a.pbrt") << "# in sub/\nImport \"b.pbrt\"\n";
  std::ofstream(dir + "/sub/b.pbrt") << "Rotate 90 0 1 0\n";
  auto ds = parse_file(dir + "/main.pbrt");
  REQUIRE(ds.size() == 3);
  CHECK(ds[0].name == "Translate");
  CHECK(ds[1].name == "Rotate");
  CHECK(ds[1].loc.file == dir + "/sub/b.pbrt");
  CHECK(ds[1].folder == dir + "/sub");
  CHECK(ds[2].name == "Scale");

  std::ofstream(dir + "/cycle.pbrt") << "\n  Include \"cycle2.pbrt\"\n";
  std::ofstream(dir + "/cycle2.pbrt") << "Include \"cycle.pbrt\"\n";
  try {
    parse_file(dir + "/cycle.pbrt");
    FAIL("a cycle was accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == dir + "/cycle2.pbrt:1:1: \"" + dir + "/cycle.pbrt\" includes itself");
  }
  // A chain 20 deep passes the cycle check but not the depth limit.
  for (int i = 0; i < 20; ++i) std::ofstream(dir + "/d" + std::to_string(i) + ".pbrt") << "Include \"d" << i + 1 << ".pbrt\"\n";
  std::ofstream(dir + "/d20.pbrt") << "\n";
  CHECK_THROWS_WITH(parse_file(dir + "/d0.pbrt"), Catch::Contains("includes nested deeper than 16"));
  std::ofstream(dir + "/zero.pbrt") << "Include \"/dev/zero\"\n";
  CHECK_THROWS_WITH(parse_file(dir + "/zero.pbrt"), Catch::Contains(dir + "/zero.pbrt:1:1: /dev/zero: pbrt scene file is not a regular file"));
  std::ofstream(dir + "/missing.pbrt") << "Include \"nowhere.pbrt\"\n";
  CHECK_THROWS_WITH(parse_file(dir + "/missing.pbrt"), Catch::Contains(dir + "/missing.pbrt:1:1: " + dir + "/nowhere.pbrt: cannot open"));
}
