// Translation of pbrt-v4 directives into Sweep JSON (renderer/pbrt/translate.h), directive by
// directive, each checked against what pbrt-v4's source defines (cited per case) and loaded by
// the ordinary JSON loader, which is the one validator.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "renderer/error.h"
#include "renderer/pbrt/parser.h"
#include "renderer/pbrt/translate.h"
#include "renderer/scene.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::pbrt;

namespace {

const char* kHead = "LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 40\nFilm \"rgb\" \"integer xresolution\" 16 \"integer yresolution\" 8\nWorldBegin\n";

ImportResult tr(const std::string& world, const std::string& head = kHead, bool strict = false) {
  ImportResult r = translate(parse_text(head + world, "t.pbrt"), {"", strict, "t.pbrt"});
  load_scene_json(r.scene, "t.json");  // must be a valid Sweep scene
  return r;
}

std::string error_of(const std::string& world, const std::string& head = kHead, bool strict = false) {
  try {
    tr(world, head, strict);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Row-major 4×4 matrix of an object's single transform step.
std::vector<double> matrix(const nlohmann::json& o) { return o["transform"][0]["matrix"].get<std::vector<double>>(); }

const ReportRow* row(const ImportResult& r, const std::string& directive, const std::string& param = "") {
  for (const auto& x : r.report)
    if (x.directive == directive && x.param == param) return &x;
  return nullptr;
}

}  // namespace

TEST_CASE("pbrt camera: LookAt and Scale -1 1 1 give pbrt's handedness, fov and lens map across", "[pbrt]") {
  // pbrt's LookAt (util/transform.cpp) builds camera +x = up × dir: looking down −z with +y up,
  // camera +x is world −x. Sweep's camera transform is camera→world, so column 0 is camera +x.
  auto r = tr("Shape \"sphere\"\n", "LookAt 0 1 3.8  0 1 0  0 1 0\nCamera \"perspective\" \"float fov\" 38\nWorldBegin\n");
  auto m = r.scene["camera"]["transform"][0]["matrix"].get<std::vector<double>>();
  CHECK(m[0] == Approx(-1));        // camera +x → world −x
  CHECK(m[5] == Approx(1));         // camera +y → world +y
  CHECK(m[10] == Approx(-1));       // camera +z → world −z (looking at the target)
  CHECK(m[3] == Approx(0));
  CHECK(m[7] == Approx(1));
  CHECK(m[11] == Approx(3.8));      // the eye
  CHECK(r.scene["camera"]["type"] == "pinhole");
  CHECK(r.scene["camera"]["fov"] == 38);
  // pbrt's default film is 1280×720 (film.cpp).
  CHECK(r.scene["film"]["resolution"] == nlohmann::json({1280, 720}));
  // The mirror of the bundled Cornell scenes: camera +x becomes world +x, red wall on the left.
  auto s = tr("Shape \"sphere\"\n", "Scale -1 1 1\nLookAt 0 1 3.8  0 1 0  0 1 0\nCamera \"perspective\" \"float lensradius\" 0.04\nWorldBegin\n");
  auto n = s.scene["camera"]["transform"][0]["matrix"].get<std::vector<double>>();
  CHECK(n[0] == Approx(1));
  CHECK(n[10] == Approx(-1));
  CHECK(s.scene["camera"]["type"] == "thin_lens");
  CHECK(s.scene["camera"]["aperture_radius"] == 0.04);
  CHECK(s.scene["camera"]["focus_distance"] == 1e6);  // pbrt-v4 cameras.cpp default
  CHECK(s.scene["camera"]["fov"] == 90);              // pbrt-v4 default fov
}

TEST_CASE("pbrt transforms: composition order, Transform column order, coordinate systems", "[pbrt]") {
  // CTM = CTM · T (pbrt's post-multiplication): Translate then Scale scales first.
  auto r = tr("Translate 1 2 3\nScale 2 2 2\nShape \"sphere\"\n"
              "AttributeBegin Transform [1 0 0 0  0 1 0 0  0 0 1 0  4 5 6 1] Shape \"sphere\" AttributeEnd\n"
              "CoordinateSystem \"here\"\nIdentity\nRotate 90 0 0 1\nShape \"sphere\"\nCoordSysTransform \"here\"\nShape \"sphere\"\n");
  auto& o = r.scene["objects"];
  REQUIRE(o.size() == 4);
  CHECK(matrix(o[0]) == std::vector<double>{2, 0, 0, 1, 0, 2, 0, 2, 0, 0, 2, 3, 0, 0, 0, 1});
  // pbrt reads Transform's 16 numbers column by column: the translation is the last four but one.
  CHECK(matrix(o[1]) == std::vector<double>{1, 0, 0, 4, 0, 1, 0, 5, 0, 0, 1, 6, 0, 0, 0, 1});
  auto rot = matrix(o[2]);  // 90° about +z maps +x to +y
  CHECK(rot[0] == Approx(0).margin(1e-12));
  CHECK(rot[4] == Approx(1));
  CHECK(matrix(o[3]) == matrix(o[0]));  // CoordSysTransform restored the named CTM
}

TEST_CASE("pbrt ActiveTransform and TransformTimes become two keyframes about the exposure centre", "[pbrt]") {
  auto r = tr("ActiveTransform StartTime\nTranslate -1 0 0\nActiveTransform EndTime\nTranslate 1 0 0\nActiveTransform All\nShape \"sphere\"\n",
              "TransformTimes 0 2\nCamera \"perspective\" \"float shutteropen\" 0 \"float shutterclose\" 2\nWorldBegin\n");
  const auto& o = r.scene["objects"][0];
  CHECK(r.scene["camera"]["exposure"] == 2);
  auto k = o["motion"]["keyframes"];
  REQUIRE(k.size() == 2);
  CHECK(k[0]["time"] == -1);
  CHECK(k[1]["time"] == 1);
  CHECK(k[0]["transform"][0]["matrix"][3] == -1);
  CHECK(k[1]["transform"][0]["matrix"][3] == 1);
  CHECK_FALSE(o.contains("transform"));
}

TEST_CASE("pbrt attributes: AttributeEnd restores transform and material, Attribute sets defaults", "[pbrt]") {
  auto r = tr("AttributeBegin\nMaterial \"diffuse\" \"rgb reflectance\" [0.1 0.2 0.3]\nTranslate 0 1 0\nShape \"sphere\"\nAttributeEnd\n"
              "Attribute \"shape\" \"float radius\" 0.25\nShape \"sphere\"\n");
  auto& o = r.scene["objects"];
  CHECK(o[0]["material"]["reflectance"] == nlohmann::json({0.1, 0.2, 0.3}));
  CHECK(o[1]["material"]["reflectance"] == 0.5);  // pbrt-v4's default material: diffuse 0.5
  CHECK_FALSE(o[1].contains("transform"));
  CHECK(o[1]["shape"]["radius"] == 0.25);
  CHECK(error_of("AttributeEnd\n") == "t.pbrt:5:1: unmatched AttributeEnd");
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "AttributeBegin ";
  CHECK(error_of(deep).find("AttributeBegin nested deeper than 4096") != std::string::npos);
}

TEST_CASE("pbrt shapes: orientation from winding, ReverseOrientation and N, quads from parallelograms", "[pbrt]") {
  const std::string tri = "Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2]";
  auto r = tr(tri + "\nReverseOrientation\n" + tri + "\n" + tri + " \"normal N\" [0 0 1 0 0 1 0 0 1]\n");
  auto& o = r.scene["objects"];
  CHECK(o[0]["shape"]["indices"] == nlohmann::json({0, 1, 2}));
  CHECK(o[1]["shape"]["indices"] == nlohmann::json({0, 2, 1}));  // flipped by ReverseOrientation
  CHECK(o[2]["shape"]["indices"] == nlohmann::json({0, 1, 2}));  // N (+z) decides, as in pbrt
  // A bilinear patch that is a parallelogram is a Sweep quad: u along p10 − p00, v along p01 − p00.
  auto b = tr("Shape \"bilinearmesh\" \"point3 P\" [0 0 0  2 0 0  0 1 0  2 1 0]\n");
  CHECK(b.scene["objects"][0]["shape"]["type"] == "quad");
  CHECK(b.scene["objects"][0]["shape"]["edge1"] == nlohmann::json({2, 0, 0}));
  // A two-triangle mesh with the unit square's uvs is the same quad (so textures map exactly).
  auto q = tr("Shape \"trianglemesh\" \"point3 P\" [0 0 0  2 0 0  2 1 0  0 1 0] \"integer indices\" [0 1 2 0 2 3]"
              " \"point2 uv\" [0 0 1 0 1 1 0 1]\n");
  CHECK(q.scene["objects"][0]["shape"]["type"] == "quad");
  CHECK(q.scene["objects"][0]["shape"]["edge2"] == nlohmann::json({0, 1, 0}));
  auto d = tr("Shape \"disk\" \"float radius\" 2 \"float height\" 0.5\n");
  CHECK(d.scene["objects"][0]["shape"]["center"] == nlohmann::json({0, 0, 0.5}));
  CHECK(d.scene["objects"][0]["shape"]["normal"] == nlohmann::json({0, 0, 1}));
  auto l = tr("Shape \"loopsubdiv\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2] \"integer levels\" 3\n");
  CHECK(row(l, "Shape \"loopsubdiv\"")->status == Status::Approximated);
  CHECK(error_of("Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 7]\n") ==
        "t.pbrt:5:53: \"integer indices\": index 7 outside the 3 points");
  // The unit-square quad's shortcut looks at the indices and normals before mesh() checks them:
  // libFuzzer's finding read P[27] there (out of bounds under AddressSanitizer). Now the same errors.
  const std::string square = "Shape \"trianglemesh\" \"point3 P\" [0 0 0  2 0 0  2 1 0  0 1 0] \"point2 uv\" [0 0 1 0 1 1 0 1]";
  CHECK(error_of(square + " \"integer indices\" [0 9 2 0 2 3]\n").find("index 9 outside the 4 points") != std::string::npos);
  CHECK(error_of(square + " \"integer indices\" [0 1 2 0 2 3] \"normal N\" [0 0 1]\n").find("needs one normal per point") != std::string::npos);
}

TEST_CASE("pbrt plymesh: ASCII and binary PLY give the same triangles", "[pbrt]") {
  std::string dir = test::temp_dir("pbrt_ply");
  std::ofstream(dir + "/a.ply") << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  {
    std::ofstream f(dir + "/b.ply", std::ios::binary);
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    float v[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    f.write(reinterpret_cast<const char*>(v), sizeof v);
    unsigned char n = 4;
    int idx[4] = {0, 1, 2, 3};
    f.write(reinterpret_cast<const char*>(&n), 1);
    f.write(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  std::ofstream(dir + "/s.pbrt") << kHead << "Shape \"plymesh\" \"string filename\" \"a.ply\"\nShape \"plymesh\" \"string filename\" \"b.ply\"\n";
  ImportResult r = import_pbrt(dir + "/s.pbrt", {dir, false, ""});
  auto& o = r.scene["objects"];
  CHECK(o[0]["shape"]["indices"] == nlohmann::json({0, 1, 2, 0, 2, 3}));  // the quad split along v0-v2
  CHECK(o[0]["shape"] == o[1]["shape"]);
  std::ofstream(dir + "/bad.pbrt") << kHead << "Shape \"plymesh\" \"string filename\" \"/dev/zero\"\n";
  CHECK_THROWS_WITH(import_pbrt(dir + "/bad.pbrt", {dir, false, ""}), Catch::Contains("bad.pbrt:5:17: /dev/zero: PLY mesh is not a regular file"));
}

TEST_CASE("pbrt materials map to Sweep's nearest, approximations reported", "[pbrt]") {
  auto r = tr("Material \"conductor\" \"spectrum eta\" \"metal-Au-eta\" \"spectrum k\" \"metal-Au-k\" \"float roughness\" 0.04\nShape \"sphere\"\n"
              "Material \"dielectric\" \"spectrum eta\" \"glass-BK7\"\nShape \"sphere\"\n"
              "Material \"dielectric\" \"float eta\" 1.33 \"float roughness\" 0.01\nShape \"sphere\"\n"
              "Material \"coateddiffuse\" \"rgb reflectance\" [0.2 0.3 0.4]\nShape \"sphere\"\n"
              "MakeNamedMaterial \"m\" \"string type\" \"diffuse\" \"float reflectance\" 0.3\nNamedMaterial \"m\"\nShape \"sphere\"\n"
              "Material \"interface\"\nShape \"sphere\"\n");
  auto& o = r.scene["objects"];
  CHECK(o[0]["material"]["metal"] == "Au");
  // pbrt's remaproughness (default true): alpha = sqrt(roughness), scattering.h RoughnessToAlpha.
  CHECK(o[0]["material"]["roughness"] == Approx(0.2));
  CHECK(o[1]["material"]["ior"] == "BK7");
  CHECK(o[2]["material"]["type"] == "rough_dielectric");
  CHECK(o[2]["material"]["roughness"] == Approx(0.1));
  CHECK(o[3]["material"]["type"] == "plastic");
  CHECK(row(r, "Material \"coateddiffuse\"")->status == Status::Approximated);
  CHECK(o[4]["material"] == "m");
  CHECK(r.scene["materials"]["m"]["reflectance"] == 0.3);
  CHECK(o[5]["material"]["type"] == "thin_sheet");
  CHECK(o[5]["material"]["alpha"] == 0);
  CHECK(error_of("NamedMaterial \"nope\"\nShape \"sphere\"\n") == "t.pbrt:5:1: NamedMaterial \"nope\" is never defined");
}

TEST_CASE("pbrt lights: RGB, blackbody and spectra normalised as pbrt's SpectrumToPhotometric does", "[pbrt]") {
  auto r = tr("AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [17 12 4] \"float scale\" 2\nShape \"sphere\"\nAttributeEnd\n"
              "AttributeBegin\nAreaLightSource \"diffuse\" \"blackbody L\" 3000 \"bool twosided\" true\nShape \"sphere\"\nAttributeEnd\n"
              "AttributeBegin\nAreaLightSource \"diffuse\" \"spectrum L\" [300 4 900 4]\nShape \"sphere\"\nAttributeEnd\n"
              "LightSource \"infinite\" \"float scale\" 0.5\n");
  auto& o = r.scene["objects"];
  CHECK(o[0]["emission"]["radiance"]["rgb"] == nlohmann::json({17, 12, 4}));
  CHECK(o[0]["emission"]["radiance"]["scale"] == 2);
  CHECK(o[1]["emission"]["radiance"]["blackbody"] == 3000);
  CHECK(o[1]["emission"]["two_sided"] == true);
  // A flat spectrum of 4 has luminance 4: divided by it, the light has luminance 1 (the scale).
  CHECK(o[2]["emission"]["radiance"]["spectrum"][0][1].get<double>() == Approx(1).epsilon(1e-6));
  CHECK(r.scene["lights"][0]["radiance"]["d65"] == 0.5);
  // pbrt's imaging ratio (film.cpp PixelSensor::Create): exposure time × ISO / 100 scales the image.
  auto h = tr("AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\nShape \"sphere\"\nAttributeEnd\n",
              "Camera \"perspective\" \"float shutterclose\" 0.5\nFilm \"rgb\" \"float iso\" 400\nWorldBegin\n");
  CHECK(h.scene["objects"][0]["emission"]["radiance"]["scale"] == 2);
}

TEST_CASE("pbrt textures, instances, film, sampler and integrator", "[pbrt]") {
  auto r = tr("Texture \"c\" \"spectrum\" \"checkerboard\" \"float uscale\" 4 \"float vscale\" 4 \"rgb tex1\" [1 0 0] \"rgb tex2\" [0 0 1]\n"
              "Material \"diffuse\" \"texture reflectance\" \"c\"\n"
              "ObjectBegin \"ball\"\nTranslate 0 1 0\nShape \"sphere\" \"float radius\" 0.5\nObjectEnd\n"
              "Translate 3 0 0\nObjectInstance \"ball\"\nTranslate 3 0 0\nObjectInstance \"ball\"\n",
              "Sampler \"halton\" \"integer pixelsamples\" 7\nIntegrator \"path\" \"integer maxdepth\" 3\n"
              "PixelFilter \"box\"\nFilm \"spectral\" \"integer xresolution\" 4 \"integer yresolution\" 4\nWorldBegin\n");
  auto& o = r.scene["objects"];
  REQUIRE(o.size() == 2);
  CHECK(o[0]["material"]["reflectance"]["texture"] == "checker");
  CHECK(o[0]["material"]["reflectance"]["color0"] == nlohmann::json({1, 0, 0}));
  CHECK(o[0]["material"]["reflectance"]["scale"] == 4);
  // Instance transform × the shape's transform inside the definition.
  CHECK(matrix(o[0])[3] == 3);
  CHECK(matrix(o[0])[7] == 1);
  CHECK(matrix(o[1])[3] == 6);
  CHECK(r.scene["sampler"]["spp"] == 7);
  CHECK(r.scene["integrator"]["max_depth"] == 3);
  CHECK(r.scene["film"]["filter"] == nlohmann::json({{"type", "box"}, {"radius", 0.5}}));
  CHECK(r.scene["film"]["type"] == "spectral");
  CHECK(r.scene["film"]["buckets"] == 16);  // pbrt-v4's nbuckets default over 360-830 nm
  // pbrt's default filter when PixelFilter is absent: Gaussian, radius 1.5, sigma 0.5 (filters.cpp).
  auto g = tr("Shape \"sphere\"\n", "WorldBegin\n");
  CHECK(g.scene["film"]["filter"] == nlohmann::json({{"type", "gaussian_pbrt"}, {"radius", 1.5}, {"sigma", 0.5}}));
  // pbrt-v4's other filters map to their Sweep namesakes with pbrt's defaults (filters.cpp).
  auto filter_of = [&](const std::string& f) { return tr("Shape \"sphere\"\n", "PixelFilter " + f + "\nWorldBegin\n").scene["film"]["filter"]; };
  CHECK(filter_of("\"mitchell\"") == nlohmann::json({{"type", "mitchell"}, {"radius", 2.0}, {"b", 1.0 / 3}, {"c", 1.0 / 3}}));
  CHECK(filter_of("\"sinc\" \"float tau\" 2") == nlohmann::json({{"type", "lanczos"}, {"radius", 4.0}, {"tau", 2.0}}));
  CHECK(filter_of("\"triangle\"") == nlohmann::json({{"type", "tent"}, {"radius", 2.0}}));
  CHECK(error_of("ObjectInstance \"none\"\n") == "t.pbrt:5:1: no object named \"none\"");
}

TEST_CASE("pbrt --strict refuses the first approximated or ignored item by its position", "[pbrt]") {
  CHECK(error_of("Shape \"sphere\"\n", "Camera \"perspective\"\nPixelFilter \"box\"\nSampler \"zsobol\"\nWorldBegin\n", true) ==
        "t.pbrt:3:1: Sampler \"zsobol\" approximated (Sweep's Owen-scrambled Sobol' (same estimate, different noise)): refused by --strict");
  CHECK(error_of("Shape \"curve\"\n", "PixelFilter \"box\"\nWorldBegin\n", true).find("t.pbrt:3:1: Shape \"curve\" ignored") == 0);
  // Exact content passes.
  CHECK(error_of("Shape \"sphere\" \"float radius\" 2\n", "PixelFilter \"box\"\nWorldBegin\n", true) == "");
}

TEST_CASE("pbrt degenerate input: a singular camera transform, an empty file, lights in instances", "[pbrt]") {
  CHECK(error_of("Shape \"sphere\"\n", "Scale 0 0 0\nCamera \"perspective\"\nWorldBegin\n") ==
        "t.pbrt:2:1: the camera transform is not invertible or not affine");
  try {
    translate({}, {"", false, "empty.pbrt"});
    FAIL("an empty scene was accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "empty.pbrt:1:1: no WorldBegin: the scene has no world block");
  }
  // pbrt-v4 drops area lights inside object definitions (with a warning): reported, not emitted.
  auto r = tr("ObjectBegin \"o\"\nAreaLightSource \"diffuse\"\nShape \"sphere\"\nObjectEnd\nObjectInstance \"o\"\n");
  CHECK_FALSE(r.scene["objects"][0].contains("emission"));
  CHECK(row(r, "Shape \"sphere\"")->status == Status::Approximated);
}
