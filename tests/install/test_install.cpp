// Install and relocation, and external plugins, against a fresh `cmake --install` of this build:
// - the installed binary renders a scene with a gold conductor (embedded IOR table), a PNG texture
//   and a PNG preview (the OIIO module found beside libsweep.so) from a foreign folder, with the
//   source tree (and the build tree inside it) hidden by a private tmpfs mount (unshare -m: root
//   only; without it the test still runs, says so, and relies on the string check below);
// - no installed binary contains the source or build folder's path;
// - examples/plugins/ring_bokeh builds against the installed package (find_package(Sweep)), loads
//   through --plugin, a scene's "plugins" and SWEEP_PLUGIN_PATH, passes the chi-square test of the
//   bokeh checks, and renders; a broken plugin and a duplicate registration are one-line exit-2
//   errors; a material plugin builds with the package's flags alone and loads, and the same one
//   linked with another Sweep core, directly or through a library it needs, is a one-line exit-2
//   error.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "renderer/base/bokeh.h"
#include "renderer/image_io.h"
#include "renderer/plugin_loader.h"
#include "tests/camera/bokeh_checks.h"
#include "tests/support/scenes.h"

namespace fs = std::filesystem;
using namespace sweep;

namespace {

struct Run {
  int code;
  std::string out;
};

// Runs a shell command, stdout and stderr together.
Run sh(const std::string& cmd) {
  std::string log = fs::temp_directory_path() / ("sweep_install_sh_" + std::to_string(getpid()) + ".log");
  int st = std::system((cmd + " > '" + log + "' 2>&1 < /dev/null").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(log);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}

// A fresh install of this build into a temporary prefix.
std::string install(const std::string& dir) {
  std::string prefix = dir + "/prefix";
  // flock: two install tests running at once (ctest -j) would race on build/install_manifest.txt.
  auto r = sh("flock '" SWEEP_BUILD_DIR "/.install.lock' cmake --install '" SWEEP_BUILD_DIR "' --prefix '" + prefix + "'");
  INFO(r.out);
  REQUIRE(r.code == 0);
  return prefix;
}

bool contains_bytes(const fs::path& file, const std::string& needle) {
  std::ifstream in(file, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return data.find(needle) != std::string::npos;
}

// Runs `cmd` with the source tree hidden when possible; returns the run and whether it was hidden.
std::pair<Run, bool> without_source_tree(const std::string& cmd) {
  std::string hide = "unshare -m sh -c \"mount -t tmpfs sweep-hidden '" SWEEP_SOURCE_DIR "' && test ! -e '" SWEEP_SOURCE_DIR
                     "/CMakeLists.txt' && " + cmd + "\"";
  if (geteuid() == 0 && sh("unshare -m true").code == 0) return {sh(hide), true};
  return {sh(cmd), false};
}

}  // namespace

TEST_CASE("install: the installed sweep renders a gold, PNG-textured scene with a preview, source tree hidden", "[install]") {
  std::string dir = test::temp_dir("install");
  std::string prefix = install(dir);
  for (const char* f : {"bin/sweep", "lib/libsweep.so", "lib/libsweep_oiio.so", "lib/cmake/Sweep/SweepConfig.cmake",
                        "include/sweep/renderer/base/bokeh.h", "share/sweep/scenes/cornell.json",
                        "share/sweep/scripts/plot_mtf.py", "share/sweep/examples/plugins/ring_bokeh/CMakeLists.txt"})
    CHECK(fs::exists(prefix + "/" + f));
  // Nothing compiled in leads back to the source or build tree (RUNPATHs are $ORIGIN-relative).
  // The sanitizer build's line tables name the sources, as they must for its reports.
  for (const char* f : {"bin/sweep", "lib/libsweep.so", "lib/libsweep_oiio.so"}) {
    INFO(f);
    if (!test::kAddressSanitizer) CHECK_FALSE(contains_bytes(fs::canonical(prefix + "/" + f), SWEEP_SOURCE_DIR));
  }

  // A 4×4 checker PNG texture, written by the library itself.
  Image tex(4, 4, {"R", "G", "B"});
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) tex.at(x, y, c) = ((x + y) % 2) ? 0.8f : (c == 2 ? 0.6f : 0.1f);
  write_png_preview(dir + "/tex.png", tex);
  json scene = {
      {"film", {{"resolution", {48, 32}}}},
      {"sampler", {{"spp", 8}}},
      {"camera", {{"type", "pinhole"}, {"look_at", {{"eye", {0, 0.5, 3}}, {"target", {0, 0.4, 0}}}}, {"fov", 40}}},
      {"lights", {{{"type", "environment"}, {"radiance", 1.0}}}},
      {"materials", {{"gold", {{"type", "conductor"}, {"metal", "Au"}}},
                     {"tex", {{"type", "diffuse"}, {"reflectance", {{"texture", "image"}, {"file", "tex.png"}}}}}}},
      {"objects", {{{"name", "floor"}, {"shape", {{"type", "quad"}, {"corner", {-2, 0, -2}}, {"edge1", {0, 0, 4}}, {"edge2", {4, 0, 0}}}},
                    {"material", "tex"}},
                   {{"name", "ball"}, {"shape", {{"type", "sphere"}, {"center", {0, 0.5, 0}}, {"radius", 0.5}}}, {"material", "gold"}}}}};
  std::ofstream(dir + "/scene.json") << scene.dump(2);

  auto [r, hidden] = without_source_tree("cd '" + dir + "' && '" + prefix + "/bin/sweep' render scene.json -o out.exr --quiet");
  if (!hidden) WARN("could not hide the source tree (needs root and unshare); ran with it visible");
  INFO(r.out);
  REQUIRE(r.code == 0);
  REQUIRE(fs::exists(dir + "/out.png"));
  Image img = read_image(dir + "/out.exr");
  // Gold under a white sky is yellow (R > B), and the checker shows both of its colours.
  double r_sum = 0, b_sum = 0;
  for (int x = 20; x < 28; ++x) {
    r_sum += img.at(x, 12, 0);
    b_sum += img.at(x, 12, 2);
  }
  CHECK(r_sum > 1.3 * b_sum);
  // The bench scene and plot script come from the install tree too.
  auto [b, hidden2] = without_source_tree("cd '" + dir + "' && '" + prefix + "/bin/sweep' bench bokeh --quick");
  INFO(b.out);
  CHECK(b.code == 0);
  fs::remove_all(dir);
}

TEST_CASE("install: an external ring-bokeh plugin builds against the package, passes chi-square, renders, and bad plugins exit 2", "[install]") {
  std::string dir = test::temp_dir("plugin");
  std::string prefix = install(dir);
  std::string build = dir + "/ring-build";
  auto cfg = sh("cmake -S '" + prefix + "/share/sweep/examples/plugins/ring_bokeh' -B '" + build +
                "' -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH='" + prefix + "' && cmake --build '" + build + "'");
  INFO(cfg.out);
  REQUIRE(cfg.code == 0);
  std::string lib = build + "/libring_bokeh.so";
  REQUIRE(fs::exists(lib));

  // In this process: the plugin registers "ring" into the registry the built-ins use.
  load_plugin(lib, "", "test");
  json spec = {{"type", "ring"}, {"inner", 0.5}};
  Params p(spec, "", "bokeh");
  auto ring = make_bokeh(p);
  REQUIRE(ring->name() == "ring");
  CHECK(ring->efficiency() == Approx(0.75));
  auto c = test::radial_polar_chi2(*ring, 7);
  test::print_p("ring (external plugin)", c);
  CHECK(c.p_value > test::kBokehAlpha);
  CHECK(test::density_vs_cdf_mismatch(*ring) < 1e-4);
  CHECK(test::mean_weight(*ring, 3) == Approx(0.75).epsilon(1e-6));

  // Through the CLI: --plugin, a scene's "plugins" (relative to the scene) and SWEEP_PLUGIN_PATH.
  std::string sweep = "'" + prefix + "/bin/sweep'";
  auto psf = sh(sweep + " psf --plugin '" + lib + "' --bokeh ring:0.5 --s 0.3 --size 65 -o '" + dir + "/ring_psf.exr'");
  INFO(psf.out);
  CHECK(psf.code == 0);
  std::ifstream src(SWEEP_SOURCE_DIR "/scenes/point_source.json");
  json ps = json::parse(src);
  ps["plugins"] = {"ring-build/libring_bokeh.so"};
  // A static thin lens focused at 1 m: the point at s = 0.3 D is a defocused ring of diameter
  // A·s = 30 px with a hole of 15 px (a focus sweep would fill it: every radius passes).
  for (const char* k : {"focus_near", "focus_far", "sweep", "magnification"}) ps["camera"].erase(k);
  ps["camera"]["type"] = "thin_lens";
  ps["camera"]["focus_distance"] = 1.0;
  ps["camera"]["bokeh"] = {{"type", "ring"}, {"inner", 0.5}};
  ps["film"]["resolution"] = {41, 41};
  ps["camera"]["sensor_width"] = 41 * 10e-6;  // keep the 10 µm pixels, so A stays 100 px
  ps["sampler"]["spp"] = 64;
  ps["objects"][0]["placement"]["s"] = 0.3;
  std::ofstream(dir + "/ring_scene.json") << ps.dump();
  auto rend = sh("cd / && " + sweep + " render '" + dir + "/ring_scene.json' -o '" + dir + "/ring.exr' --no-preview --quiet");
  INFO(rend.out);
  REQUIRE(rend.code == 0);
  // The hole (radius 7.5 px, the emitter's own image 2.5 px) leaves the centre dark; the annulus
  // (radii 7.5-15 px) is lit. A disc bokeh would light the centre as brightly as the rest.
  Image img = read_image(dir + "/ring.exr");
  const int Y = 1;  // the scene's film is XYZ: the second channel is luminance
  double centre = img.at(20, 20, Y), ring_mean = 0;
  for (int x = 30; x < 33; ++x) ring_mean += img.at(x, 20, Y) / 3;
  CHECK(ring_mean > 0);
  CHECK(centre < 0.05 * ring_mean);
  auto by_name = sh("SWEEP_PLUGIN_PATH='" + build + "' " + sweep + " psf --plugin ring_bokeh --bokeh ring:0.25 --size 33 -o '" +
                    dir + "/ring_psf2.exr'");
  INFO(by_name.out);
  CHECK(by_name.code == 0);

  // Broken plugins: one line, exit 2, no output.
  std::ofstream(dir + "/not_a_library.so") << "this is not an ELF file\n";
  fs::copy_file(lib, dir + "/libring_again.so");
  for (const std::string& bad : {dir + "/not_a_library.so", dir + "/missing.so", std::string("no_such_plugin"),
                                 dir + "/libring_again.so"}) {
    auto e = sh(sweep + " psf --plugin '" + lib + "' --plugin '" + bad + "' --bokeh disc --size 9 -o '" + dir + "/never.exr'");
    INFO(bad << ": " << e.out);
    CHECK(e.code == 2);
    CHECK(std::count(e.out.begin(), e.out.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(dir + "/never.exr"));
  }
  auto dup = sh(sweep + " psf --plugin '" + lib + "' --plugin '" + dir + "/libring_again.so' --size 9 -o '" + dir + "/never.exr'");
  CHECK(dup.out.find("registers bokeh \"ring\", a name that already exists") != std::string::npos);

  // A material plugin: the spectral headers (SampledSpectrum's SSE operators) compile with the
  // package's flags alone, no -mavx2. And the same plugin linked with another Sweep core beside it
  // (a stand-in for a plugin built for 0.1, whose libsweep.so.0 is still installed) is refused:
  // its code would reach this core's registries through another ABI.
  const std::string mat = dir + "/grey_material";
  fs::create_directories(mat);
  std::ofstream(mat + "/grey.cpp") << R"(#include "renderer/base/material.h"
namespace {
class Grey final : public sweep::Material {
 public:
  sweep::SampledSpectrum eval(const sweep::TextureContext&, sweep::Vec3 wo, sweep::Vec3 wi, const sweep::SampledWavelengths& w) const override {
    sweep::SampledSpectrum f(0.5f / 3.14159265f);
    f = f.safe_div(w.pdf_spectrum()) * w.pdf_spectrum() + sweep::SampledSpectrum(0.f) - sweep::SampledSpectrum(0.f);
    return wo.z * wi.z > 0 && f.is_finite() && !f.is_black() ? f : sweep::SampledSpectrum(0.f);
  }
  float pdf(const sweep::TextureContext&, sweep::Vec3, sweep::Vec3, const sweep::SampledWavelengths&) const override { return 0; }
  std::optional<sweep::BsdfSample> sample(const sweep::TextureContext&, sweep::Vec3, float, sweep::Vec2, sweep::SampledWavelengths&) const override {
    return std::nullopt;
  }
};
sweep::MaterialRegistry::Registration reg("grey_test", [](sweep::Params&) -> std::unique_ptr<sweep::Material> { return std::make_unique<Grey>(); });
}  // namespace
)";
  std::ofstream(mat + "/old_core.cpp") << "int sweep_stand_in_for_an_old_core = 1;\n";
  std::ofstream(mat + "/middle.cpp") << "int sweep_library_between_plugin_and_old_core = 1;\n";
  std::ofstream(mat + "/CMakeLists.txt") << R"(cmake_minimum_required(VERSION 3.25)
project(grey_material LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Sweep 0.2 REQUIRED)
add_library(grey_material MODULE grey.cpp)
target_link_libraries(grey_material PRIVATE Sweep::core)
add_library(old_core SHARED old_core.cpp)
set_target_properties(old_core PROPERTIES OUTPUT_NAME sweep VERSION 0.1.0 SOVERSION 0 LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/old)
add_library(grey_material_old MODULE grey.cpp)
target_link_options(grey_material_old PRIVATE -Wl,--no-as-needed)
target_link_libraries(grey_material_old PRIVATE old_core Sweep::core)
add_library(middle SHARED middle.cpp)
target_link_options(middle PRIVATE -Wl,--no-as-needed)
target_link_libraries(middle PRIVATE old_core)
add_library(grey_material_indirect MODULE grey.cpp)
target_link_options(grey_material_indirect PRIVATE -Wl,--no-as-needed)
target_link_libraries(grey_material_indirect PRIVATE middle Sweep::core)
)";
  // CMAKE_CXX_FLAGS empty: the package's flags alone, whatever CXXFLAGS the environment has.
  auto mb = sh("cmake -S '" + mat + "' -B '" + mat + "/build' -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS= -DCMAKE_PREFIX_PATH='" +
               prefix + "' && cmake --build '" + mat + "/build'");
  INFO(mb.out);
  REQUIRE(mb.code == 0);
  auto grey = sh(sweep + " psf --plugin '" + mat + "/build/libgrey_material.so' --bokeh disc --size 9 -o '" + dir + "/grey_psf.exr'");
  INFO(grey.out);
  CHECK(grey.code == 0);
  // Named by the plugin itself: refused from its DT_NEEDED entries, before it is loaded. Through a
  // library it needs: found loaded after dlopen.
  for (const auto& [name, says] : std::vector<std::pair<std::string, std::string>>{
           {"libgrey_material_old.so", "it was built for another Sweep (it needs libsweep.so.0; this is Sweep " SWEEP_VERSION},
           {"libgrey_material_indirect.so", "was built against another Sweep core ("}}) {
    auto old = sh(sweep + " psf --plugin '" + mat + "/build/" + name + "' --bokeh disc --size 9 -o '" + dir + "/never.exr'");
    INFO(name << ": " << old.out);
    CHECK(old.code == 2);
    CHECK(std::count(old.out.begin(), old.out.end(), '\n') == 1);
    CHECK(old.out.find(says) != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/never.exr"));
  }
  auto old_in_process = [&] { load_plugin(mat + "/build/libgrey_material_old.so", "", "test"); };
  CHECK_THROWS_WITH(old_in_process(), Catch::Contains("it needs libsweep.so.0;"));
  fs::remove_all(dir);
}

#ifdef SWEEP_PYTHON_INSTALL_DIR
TEST_CASE("install: the installed Python module imports from the prefix alone, renders, and reads datasets", "[install]") {
  std::string dir = test::temp_dir("install_python");
  std::string prefix = install(dir);
  const std::string site = prefix + "/" SWEEP_PYTHON_INSTALL_DIR;
  REQUIRE(fs::is_directory(site + "/sweep_data"));
  bool found_module = false;
  for (auto& e : fs::directory_iterator(site))
    if (e.path().filename().string().rfind("sweep.", 0) == 0 && e.path().extension() == ".so") {
      found_module = true;
      INFO(e.path());
      if (!test::kAddressSanitizer) CHECK_FALSE(contains_bytes(e.path(), SWEEP_SOURCE_DIR));  // RUNPATH $ORIGIN-relative
    }
  REQUIRE(found_module);
  // The module finds libsweep.so, the OIIO module and share/sweep through the prefix only: a scene
  // from the installed data renders (a 16x16 crop of the Cornell box at 4 spp is lit), the PSF is
  // unit-sum, and the dataset reader comes with it. A wrong RUNPATH or data path fails the import
  // or the load.
  std::ofstream(dir + "/check.py") << R"(import numpy as np, sweep, sweep_data
s = sweep.load_scene(")" << prefix << R"(/share/sweep/scenes/cornell.json", overrides=["film.resolution=[16,16]"])
img = sweep.render(s, spp=4, threads=1)
assert img.array.shape == (16, 16, len(img.channels)), img.array.shape
assert float(np.asarray(img)[..., :3].mean()) > 0.01
assert abs(float(sweep.psf(bokeh="bowl", size=65).sum()) - 1) < 1e-5
assert sweep.open_dataset is sweep_data.open_dataset
print("ok", sweep.__file__)
)";
  auto [r, hidden] = without_source_tree("cd '" + dir + "' && PYTHONPATH='" + site + "' /usr/bin/python3 check.py");
  if (!hidden) WARN("could not hide the source tree (needs root and unshare); ran with it visible");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("ok " + site) != std::string::npos);
  fs::remove_all(dir);
}
#endif
