// Films through the CLI: a spectral render's EXR read back through OpenImageIO (the project's OIIO
// module, as any OIIO-based tool would read it) and through OpenEXR (channel names, order, pixel
// type, the layout's attributes); bad film keys are one-line errors naming the file and JSON path.
#include <catch2/catch.hpp>

#include <dlfcn.h>

#include <filesystem>
#include <fstream>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

const char* kScene = R"({
  "film": {"resolution": [8, 6], "type": "spectral", "wavelengths": [380, 400, 450, 552.5, 600, 700, 780]},
  "integrator": {"type": "path", "aovs": ["Z"]},
  "camera": {"type": "pinhole", "fov": 40},
  "objects": [
    {"name": "ball", "shape": {"type": "sphere", "center": [0, 0, -3], "radius": 1},
     "material": {"type": "diffuse", "reflectance": [0.7, 0.3, 0.2]}},
    {"name": "lamp", "shape": {"type": "quad", "corner": [-2, 2, -4], "edge1": [4, 0, 0], "edge2": [0, 0, 4]},
     "emission": {"radiance": {"blackbody": 5000, "scale": 3}, "two_sided": true}}
  ]
})";

// The OIIO module's reader (renderer/oiio/oiio_module.cpp), loaded as renderer/image_io.cpp does.
using OiioRead = bool (*)(const char*, Image*, std::string*);
OiioRead oiio_read() {
  void* h = dlopen((std::string(SWEEP_BUILD_DIR) + "/libsweep_oiio.so").c_str(), RTLD_NOW | RTLD_LOCAL);
  REQUIRE(h != nullptr);
  auto f = (OiioRead)dlsym(h, "sweep_oiio_read");
  REQUIRE(f != nullptr);
  return f;
}

double wavelength_of(const std::string& channel) {
  // "S0.552,500000nm" -> 552.5
  REQUIRE(channel.rfind("S0.", 0) == 0);
  REQUIRE(channel.size() > 5);
  REQUIRE(channel.substr(channel.size() - 2) == "nm");
  std::string num = channel.substr(3, channel.size() - 5);
  REQUIRE(num.find('.') == std::string::npos);  // the decimal mark is a comma
  auto comma = num.find(',');
  REQUIRE(comma != std::string::npos);
  CHECK(num.size() - comma - 1 == 6);  // six decimals
  num[comma] = '.';
  return std::stod(num);
}

}  // namespace

TEST_CASE("spectral film EXR: the layout's channel names and attributes, read back by OpenImageIO and OpenEXR", "[film][cli]") {
  std::string dir = temp_dir("spectral_exr");
  std::ofstream(dir + "/s.json") << kScene;
  auto r = run_sweep("render " + dir + "/s.json -o " + dir + "/out.exr --spp 4 --quiet --no-preview");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string file = dir + "/out.exr";
  const std::vector<double> centres = {390, 425, 501.25, 576.25, 650, 740};

  // OpenEXR: every channel float32, the layout's string attributes.
  {
    Imf::InputFile in(file.c_str());
    const Imf::Header& h = in.header();
    std::vector<std::string> names;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
      names.push_back(it.name());
      CHECK(it.channel().type == Imf::FLOAT);
    }
    // R, G, B, the opaque A the writer adds beside further channels, Z and the buckets.
    CHECK(names.size() == 4 + centres.size() + 1);
    auto* version = h.findTypedAttribute<Imf::StringAttribute>("spectralLayoutVersion");
    auto* units = h.findTypedAttribute<Imf::StringAttribute>("emissiveUnits");
    REQUIRE(version != nullptr);
    REQUIRE(units != nullptr);
    CHECK(version->value() == "1.0");
    CHECK(units->value() == "W.m^-2.sr^-1");
    CHECK(h.findTypedAttribute<Imf::StringAttribute>("sweep:sceneHash") != nullptr);  // the usual header too
  }

  // OpenImageIO: R, G, B first (then Z, which OIIO's EXR reader also moves forward), and the
  // spectral channels sorted by wavelength by the reader; the same pixels as the OpenEXR path.
  Image oiio;
  std::string err;
  REQUIRE(oiio_read()(file.c_str(), &oiio, &err));
  REQUIRE(oiio.nchannels() == 4 + int(centres.size()) + 1);
  CHECK(oiio.channels[0] == "R");
  CHECK(oiio.channels[1] == "G");
  CHECK(oiio.channels[2] == "B");
  // A fourth, so that a converter's alpha is the opaque A and not Z.
  CHECK(oiio.channels[3] == "A");
  CHECK(oiio.channel_index("Z") >= 4);
  std::vector<std::string> spectral;
  for (auto& c : oiio.channels)
    if (c.rfind("S0.", 0) == 0) spectral.push_back(c);
  REQUIRE(spectral.size() == centres.size());
  CHECK(spectral[0] == "S0.390,000000nm");
  CHECK(spectral[2] == "S0.501,250000nm");
  for (size_t i = 0; i < centres.size(); ++i) CHECK(wavelength_of(spectral[i]) == Approx(centres[i]).margin(1e-9));
  Image exr = read_image(file);
  // Sweep's own reader drops the synthetic A (sweep:syntheticAlpha); every other channel matches.
  REQUIRE(exr.nchannels() == oiio.nchannels() - 1);
  CHECK(exr.channel_index("A") < 0);
  double total = 0;
  for (int c = 0; c < oiio.nchannels(); ++c) {
    if (oiio.channels[c] == "A") continue;
    int e = exr.channel_index(oiio.channels[c]);
    REQUIRE(e >= 0);
    for (int y = 0; y < oiio.height; ++y)
      for (int x = 0; x < oiio.width; ++x) {
        CHECK(oiio.at(x, y, c) == exr.at(x, y, e));
        total += oiio.at(x, y, c);
      }
  }
  CHECK(total > 0);  // a lit image, not zeros
}

TEST_CASE("bad film keys: one-line error naming the file and JSON path, exit code 2, no output", "[film][cli][badinput]") {
  struct Case {
    const char* what;
    std::string set, expect;
  };
  const std::vector<Case> cases = {
      {"zero buckets", "--set film.buckets=0", "film.buckets: value 0 out of range"},
      {"fractional buckets", "--set film.buckets=2.5", "film.buckets"},
      {"decreasing wavelengths", "--set film.buckets=null --set 'film.wavelengths=[400,500,450]'", "film.wavelengths[2]: bucket edges must be strictly increasing"},
      {"repeated wavelength", "--set film.buckets=null --set 'film.wavelengths=[400,500,500]'", "film.wavelengths[2]"},
      {"wavelength below 360 nm", "--set film.buckets=null --set 'film.wavelengths=[300,500]'", "film.wavelengths[0]: edge 300"},
      {"wavelength above 830 nm", "--set film.buckets=null --set 'film.wavelengths=[500,900]'", "film.wavelengths[1]"},
      {"one wavelength", "--set film.buckets=null --set 'film.wavelengths=[500]'", "film.wavelengths: expected the bucket edges"},
      {"buckets and wavelengths", "--set 'film.wavelengths=[400,500]'", "film.buckets: give either"},
      {"unknown film type", "--set film.type=sepia", "film.type: unknown film \"sepia\": expected one of rgb, spectral"},
      {"spectral key on the rgb film", "--set film.type=rgb", "film.buckets: unknown key"},
  };
  for (const auto& c : cases) {
    std::string dir = temp_dir("badfilm");
    std::ofstream(dir + "/scene.json") << R"({
      "film": {"resolution": [8, 8], "type": "spectral", "buckets": 4},
      "camera": {"type": "pinhole"},
      "objects": [{"name": "lamp", "shape": {"type": "sphere", "center": [0, 0, -3], "radius": 1}, "emission": {"radiance": 1}}]
    })";
    auto r = run_sweep_bounded("render " + dir + "/scene.json -o " + dir + "/out.exr --quiet " + c.set);
    INFO(c.what << ": exit " << r.exit_code << ", stderr: " << r.err);
    CHECK_FALSE(r.timed_out);  // a bad input fails fast, under kHostileMiB of address space
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(r.err.find("scene.json") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    int files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename() != "scene.json";
    CHECK(files == 0);
  }
}
