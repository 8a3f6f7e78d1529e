// Bad pbrt-v4 input through the CLI (sweep import, sweep render of a .pbrt): one line naming
// file:line:col, exit status 2, and no output file (the style of tests/renderer/test_bad_input.cpp).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

const std::string kGood =
    "LookAt 0 0 5 0 0 0 0 1 0\nCamera \"perspective\" \"float fov\" 30\n"
    "Film \"rgb\" \"integer xresolution\" 8 \"integer yresolution\" 8\nWorldBegin\n"
    "AreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\nShape \"sphere\" \"float radius\" 0.5\n";

struct Case {
  const char* what;
  std::string scene;   // replaces the world block's last line
  std::string expect;  // the error must contain it
};

}  // namespace

TEST_CASE("the good pbrt scene imports, and renders in memory", "[badinput][cli][pbrt]") {
  std::string dir = temp_dir("pbrt_good");
  std::ofstream(dir + "/s.pbrt") << kGood;
  auto r = run_sweep("import " + dir + "/s.pbrt -o " + dir + "/s.json --report");
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("Shape \"sphere\"") != std::string::npos);
  CHECK(std::filesystem::exists(dir + "/s.json"));
  auto q = run_sweep("render " + dir + "/s.pbrt -o " + dir + "/out.exr --quiet --no-preview");
  CHECK(q.exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/out.exr"));
  auto i = run_sweep("info " + dir + "/s.pbrt");
  CHECK(i.exit_code == 0);
  CHECK(i.out.find("\"objects\"") != std::string::npos);
}

TEST_CASE("malformed pbrt scenes: one line with file:line:col, exit 2, no output", "[badinput][cli][pbrt]") {
  const std::vector<Case> cases = {
      {"unknown directive", "Shpe \"sphere\"", "s.pbrt:6:1: unknown directive Shpe"},
      {"unknown parameter type", "Shape \"sphere\" \"floot radius\" 1", "s.pbrt:6:16: unknown parameter type \"floot\""},
      {"bad token for a number", "Translate 1 two 3", "s.pbrt:6:13: expected a number, got \"two\""},
      {"number out of range", "Shape \"sphere\" \"float radius\" 1e400", "s.pbrt:6:31: number 1e400 out of range"},
      {"string running into a newline", "Shape \"sphere", "s.pbrt:6:7: newline inside a string"},
      {"missing include", "Include \"nowhere.pbrt\"", "s.pbrt:6:1:"},
      {"include of /dev/zero", "Include \"/dev/zero\"", "s.pbrt:6:1: /dev/zero: pbrt scene file is not a regular file"},
      {"self include", "Include \"s.pbrt\"", "includes itself"},
      []() {
        std::string a;
        for (int i = 0; i < 100000; ++i) a += "1 ";
        return Case{"huge array of the wrong arity", "Shape \"trianglemesh\" \"point3 P\" [" + a + "2]", "needs a multiple of 3 values, got 100001"};
      }(),
      {"a 200000-digit number (the message stays short)", "Translate 1 2 " + std::string(200000, '9'), "s.pbrt:6:15: number 9999999999999999999999999999999999999... out of range"},
      {"negative radius", "Shape \"sphere\" \"float radius\" -1", "s.pbrt:6:16: \"float radius\": must be > 0"},
      {"index past the points", "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 3]", "index 3 outside"},
      {"unmatched AttributeEnd", "AttributeEnd", "s.pbrt:6:1: unmatched AttributeEnd"},
      {"undefined named material", "NamedMaterial \"x\"", "s.pbrt:6:1: NamedMaterial \"x\" is never defined"},
      {"undefined texture", "Material \"diffuse\" \"texture reflectance\" \"t\"", "no texture named \"t\""},
      {"camera inside the world", "Camera \"perspective\"", "s.pbrt:6:1: Camera inside the world block"},
  };
  for (const auto& c : cases) {
    std::string dir = temp_dir("pbrt_bad");
    std::string text = kGood.substr(0, kGood.rfind("Shape")) + c.scene + "\n";
    std::ofstream(dir + "/s.pbrt") << text;
    for (const std::string& cmd : {"import " + dir + "/s.pbrt -o " + dir + "/s.json", "render " + dir + "/s.pbrt -o " + dir + "/out.exr --quiet"}) {
      auto r = run_sweep_bounded(cmd);
      INFO(c.what << " (" << cmd.substr(0, 6) << "): exit " << r.exit_code << ", stderr: " << r.err);
      CHECK_FALSE(r.timed_out);  // a bad input fails fast, under kHostileMiB of address space
      CHECK(r.exit_code == 2);
      CHECK(r.err.find(c.expect) != std::string::npos);
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    }
    int files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename() != "s.pbrt";
    CHECK(files == 0);
  }
  // --strict refuses what --report calls approximated, with its position.
  std::string dir = temp_dir("pbrt_strict");
  std::ofstream(dir + "/ok.pbrt") << kGood;  // all exact (pbrt's default Gaussian is gaussian_pbrt)
  CHECK(run_sweep("import " + dir + "/ok.pbrt -o " + dir + "/ok.json --strict").exit_code == 0);
  std::string scene = kGood;
  scene.insert(scene.find("WorldBegin"), "PixelFilter \"gaussian\" \"float xradius\" 1 \"float yradius\" 2\n");
  std::ofstream(dir + "/s.pbrt") << scene;
  auto r = run_sweep("import " + dir + "/s.pbrt -o " + dir + "/s.json --strict");
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("s.pbrt:4:") != std::string::npos);
  CHECK(r.err.find("approximated") != std::string::npos);
  CHECK(r.err.find("refused by --strict") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir + "/s.json"));
}

TEST_CASE("a translation the loader refuses names the pbrt file first, for import and render alike", "[badinput][cli][pbrt]") {
  // The translator keeps an image map's file name; the loader is the one that finds it missing.
  std::string dir = temp_dir("pbrt_loader_error");
  std::string text = kGood.substr(0, kGood.rfind("AreaLightSource")) +
                     "Texture \"t\" \"spectrum\" \"imagemap\" \"string filename\" \"nowhere.png\"\n"
                     "Material \"diffuse\" \"texture reflectance\" \"t\"\nShape \"sphere\" \"float radius\" 0.5\n";
  std::ofstream(dir + "/s.pbrt") << text;
  for (const std::string& cmd : {"import " + dir + "/s.pbrt -o " + dir + "/s.json", "render " + dir + "/s.pbrt -o " + dir + "/out.exr --quiet"}) {
    auto r = run_sweep_bounded(cmd);
    INFO(cmd << ": exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind("sweep: error: " + dir + "/s.pbrt: ", 0) == 0);  // leads with the user's file
    CHECK(r.err.find("nowhere.png") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename() != "s.pbrt";
  CHECK(files == 0);
}
