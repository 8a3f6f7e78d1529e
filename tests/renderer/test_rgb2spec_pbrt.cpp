// pbrt-v4's RGB upsampling (renderer/rgb2spec_pbrt.h, "upsampling": "pbrt_table", `--pbrt-colors`):
// checked against an independent re-implementation of pbrt's table generator and lookup in numpy
// (its values below), against the trilinear interpolation of corner fits computed here separately,
// and for leaving the exact mode and the JSON of Sweep scenes as they were.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>

#include "renderer/base/texture.h"
#include "renderer/error.h"
#include "renderer/params.h"
#include "renderer/pbrt/parser.h"
#include "renderer/pbrt/translate.h"
#include "renderer/rgb2spec_pbrt.h"
#include "renderer/rgb2spec_refine.h"
#include "renderer/scene.h"
#include "renderer/spectrum.h"
#include "tests/support/scenes.h"

using namespace sweep;

namespace {

const float kProbe[4] = {400, 500, 600, 700};

// Largest relative difference of two spectra at 360..830 nm in 5 nm steps, plus 1e-6 absolute (a
// channel near 0 is a difference of large terms, rounded in float as pbrt rounds it).
double spectrum_difference(const SigmoidPolynomial& a, const SigmoidPolynomial& b) {
  double e = 0;
  for (float l = 360; l <= 830; l += 5) e = std::max(e, std::abs(a(l) - b(l)) / (std::abs(b(l)) + 1e-6));
  return e;
}

double smoothstep(double x) { return x * x * (3 - 2 * x); }

}  // namespace

TEST_CASE("pbrt upsampling: the Cornell colours match a numpy re-implementation of pbrt-v4's table", "[color][pbrt]") {
  // The reference: /usr/bin/python3 with numpy, written from pbrt-v4's rgb2spec_opt.cpp (CIELAB
  // Gauss-Newton on the Simpson 3/8 rule, its matrices, its column order and starts) and
  // RGBToSpectrumTable::operator() (commit 5f7a606), in double with pbrt's float storage; S at 400,
  // 500, 600 and 700 nm. Its light (17, 12, 4) through pbrt's film (1 nm CIE) is
  // 16.9999 / 11.9963 / 3.9933, pbrt-v4's measured 17.000 / 11.996 / 3.993 (docs/pbrt-import.md).
  struct Case {
    Vec3 rgb;
    int maxc, xi, yi, zi;
    double s[4];
  };
  const Case cases[] = {
      {{0.63f, 0.065f, 0.05f}, 0, 6, 5, 35, {0.11928514, 0.05479711, 0.32747445, 0.98167392}},  // red wall
      {{0.14f, 0.45f, 0.091f}, 1, 12, 19, 30, {0.02327919, 0.33264593, 0.25496218, 0.01660717}},  // green wall
      {Vec3{17, 12, 4} / 34.f, 0, 44, 14, 31, {0.06899283, 0.24565418, 0.44812839, 0.38286181}},  // light / (2·max)
      {{0.9f, 0.01f, 0.f}, 0, 0, 0, 45, {0.05580345, 0.01334807, 0.62723214, 0.99814477}},  // a boundary column
      {{0.02f, 0.02f, 0.9f}, 2, 1, 1, 45, {0.98709837, 0.19573848, 0.0241516, 0.03150818}},
      {{0.5f, 0.5f, 0.2f}, 1, 25, 62, 31, {0.09447292, 0.38989507, 0.51522445, 0.2371934}},  // r = g: pbrt takes g
      {{0.004f, 0.002f, 0.001f}, 0, 31, 15, 7, {0.00079812, 0.00146236, 0.00294863, 0.00671599}},  // below z node 12
      {{0.999f, 0.98f, 0.97f}, 0, 61, 61, 57, {0.98232152, 0.97294506, 0.9918632, 0.99806727}},
  };
  for (const Case& c : cases) {
    INFO("rgb " << c.rgb.x << ", " << c.rgb.y << ", " << c.rgb.z);
    PbrtTableCell cell = pbrt_table_cell(c.rgb);
    CHECK(cell.maxc == c.maxc);
    CHECK(cell.xi == c.xi);
    CHECK(cell.yi == c.yi);
    CHECK(cell.zi == c.zi);
    SigmoidPolynomial p = rgb_to_sigmoid_pbrt(c.rgb);
    // 3e-5: pbrt's (and this) float interpolation of λ-space coefficients rounds S by ~1e-5.
    for (int i = 0; i < 4; ++i) CHECK(std::abs(p(kProbe[i]) / c.s[i] - 1) < 3e-5);
  }
}

TEST_CASE("pbrt upsampling: a value is the trilinear interpolation of its cell's corner fits, fitted here separately", "[color][pbrt]") {
  // Independently of rgb2spec_pbrt.cpp's lookup and column cache: the cell from pbrt's definition
  // (double-precision nodes, a linear scan), each corner fitted from zero (not from its column
  // neighbour, as pbrt's generator does; away from the gamut boundary both converge to the same
  // fit), and the interpolation in double.
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> u(0.02f, 1.f);
  for (int n = 0; n < 24; ++n) {
    Vec3 rgb{u(rng), u(rng), u(rng)};
    if (n % 3 == 1) rgb[n % 2] *= 0.1f;  // saturated
    INFO("rgb " << rgb.x << ", " << rgb.y << ", " << rgb.z);
    int maxc = rgb.x > rgb.y ? (rgb.x > rgb.z ? 0 : 2) : (rgb.y > rgb.z ? 1 : 2);
    double z = rgb[maxc], x = double(rgb[(maxc + 1) % 3]) * 63 / z, y = double(rgb[(maxc + 2) % 3]) * 63 / z;
    int xi = std::min(int(x), 62), yi = std::min(int(y), 62), zi = 0;
    for (int k = 0; k < 63; ++k)
      if (smoothstep(smoothstep(k / 63.0)) < z) zi = k;
    double z0 = smoothstep(smoothstep(zi / 63.0)), z1 = smoothstep(smoothstep((zi + 1) / 63.0));
    double dx = x - xi, dy = y - yi, dz = (z - z0) / (z1 - z0);
    double c[3] = {0, 0, 0};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int d = 0; d < 2; ++d) {
          std::array<double, 3> fit{0, 0, 0};
          pbrt_gauss_newton(pbrt_table_entry_rgb(maxc, xi + a, yi + b, zi + d), fit);
          std::array<float, 3> e = pbrt_lambda_coefficients(fit);
          // The table's entry, by pbrt's column order, is the same fit (to 1e-4: both stop at a
          // squared CIELAB residual below 1e-6, and are stored in float; measured up to 2e-5).
          std::array<float, 3> t = pbrt_table_entry(maxc, xi + a, yi + b, zi + d);
          CHECK(spectrum_difference(pbrt_polynomial_from_lambda(t), pbrt_polynomial_from_lambda(e)) < 1e-4);
          double w = (a ? dx : 1 - dx) * (b ? dy : 1 - dy) * (d ? dz : 1 - dz);
          for (int i = 0; i < 3; ++i) c[i] += w * e[i];
        }
    SigmoidPolynomial want = pbrt_polynomial_from_lambda({float(c[0]), float(c[1]), float(c[2])});
    CHECK(spectrum_difference(rgb_to_sigmoid_pbrt(rgb), want) < 1e-4);
  }
}

TEST_CASE("pbrt upsampling: the light (17, 12, 4) keeps pbrt's blue loss, the exact mode its round trip", "[color][pbrt]") {
  const Vec3 L{17, 12, 4};
  auto through = [&](RgbUpsampling m) {
    auto v = film_srgb_of_polynomial(rgb_to_sigmoid(L / 34.f, m));
    for (double& x : v) x *= 34;
    return v;
  };
  auto exact = through(RgbUpsampling::Exact), table = through(RgbUpsampling::PbrtTable);
  INFO("exact " << exact[0] << " " << exact[1] << " " << exact[2] << ", pbrt table " << table[0] << " " << table[1] << " " << table[2]);
  for (int k = 0; k < 3; ++k) CHECK(std::abs(exact[k] / L[k] - 1) < 1e-4);
  // The numpy model through Sweep's film, whose CMFs are the 5 nm table Sprague-interpolated to
  // 1 nm: 16.99989 / 11.99620 / 3.99328 (pbrt's own film, the CIE's 1 nm table: 16.99987 /
  // 11.99627 / 3.99333; Sweep's film with the 5 nm table interpolated linearly gave 16.9976 /
  // 11.9940 / 3.99437).
  CHECK(table[0] == Approx(16.99989).epsilon(5e-5));
  CHECK(table[1] == Approx(11.99620).epsilon(5e-5));
  CHECK(table[2] == Approx(3.99328).epsilon(5e-5));
  // The default is the exact fit, unchanged.
  SigmoidPolynomial d = rgb_to_sigmoid(Vec3{0.63f, 0.065f, 0.05f}), e = rgb_to_sigmoid(Vec3{0.63f, 0.065f, 0.05f}, RgbUpsampling::Exact);
  CHECK(d.c0 == e.c0);
  CHECK(d.c1 == e.c1);
  CHECK(d.c2 == e.c2);
  // Grey is pbrt's constant in both.
  CHECK(rgb_to_sigmoid_pbrt(Vec3{0.73f, 0.73f, 0.73f})(550) == Approx(0.73).epsilon(1e-6));
}

TEST_CASE("pbrt upsampling: the scene key \"upsampling\" is checked, and its absence changes nothing", "[color][pbrt]") {
  auto spectrum = [](const json& v) {
    json m = {{"reflectance", v}};
    Params p(m, "test.json", "material");
    SpectrumPtr s = parse_spectrum(p, "reflectance", SpectrumKind::Albedo);
    p.check_unused();
    return s;
  };
  const json rgb = {0.14, 0.45, 0.091};
  SpectrumPtr plain = spectrum(rgb), exact = spectrum({{"rgb", rgb}, {"upsampling", "exact"}}),
              table = spectrum({{"rgb", rgb}, {"upsampling", "pbrt_table"}});
  SigmoidPolynomial want = rgb_to_sigmoid_pbrt(Vec3{0.14f, 0.45f, 0.091f});
  double differ = 0;
  for (float l = 360; l <= 830; l += 10) {
    CHECK(plain->value(l) == exact->value(l));
    CHECK(table->value(l) == want(l));
    differ = std::max(differ, std::abs(double(table->value(l)) / plain->value(l) - 1));
  }
  CHECK(differ > 5e-4);  // the two modes differ (by 0.12 % at most for this green: enough for 0.5 % in its blue)
  // An emitter: 2·max scaling as pbrt's RGBIlluminantSpectrum, times D65.
  json e = {{"radiance", {{"rgb", {17, 12, 4}}, {"upsampling", "pbrt_table"}}}};
  Params pe(e, "test.json", "emission");
  SpectrumPtr light = parse_spectrum(pe, "radiance", SpectrumKind::Illuminant);
  CHECK(light->value(600) == Approx(34 * rgb_to_sigmoid_pbrt(Vec3{17, 12, 4} / 34.f)(600) * make_d65(1)->value(600)).epsilon(1e-6));
  CHECK_THROWS_WITH(spectrum({{"rgb", rgb}, {"upsampling", "pbrt"}}),
                    Catch::Contains("test.json") && Catch::Contains("material.reflectance.upsampling") &&
                        Catch::Contains("pbrt_table"));
  CHECK_THROWS_WITH(spectrum({{"rgb", rgb}, {"upsampling", 1}}), Catch::Contains("material.reflectance.upsampling"));
}

TEST_CASE("pbrt upsampling: --pbrt-colors marks RGB reflectances and emitters, and only with it", "[color][pbrt]") {
  const std::string src =
      "LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 40\nFilm \"rgb\" \"integer xresolution\" 16 "
      "\"integer yresolution\" 8\nWorldBegin\n"
      "Material \"diffuse\" \"rgb reflectance\" [0.63 0.065 0.05]\nShape \"sphere\"\n"
      "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [17 12 4]\nShape \"sphere\" \"float radius\" 0.1\nAttributeEnd\n";
  auto d = sweep::pbrt::parse_text(src, "t.pbrt");
  sweep::pbrt::ImportOptions plain{"", false, "t.pbrt"}, colors{"", false, "t.pbrt", true};
  json a = sweep::pbrt::translate(d, plain).scene, b = sweep::pbrt::translate(d, colors).scene;
  CHECK(a["objects"][0]["material"]["reflectance"] == json({0.63, 0.065, 0.05}));
  CHECK(a["objects"][1]["emission"]["radiance"].count("upsampling") == 0);
  CHECK(b["objects"][0]["material"]["reflectance"] == json({{"rgb", {0.63, 0.065, 0.05}}, {"upsampling", "pbrt_table"}}));
  CHECK(b["objects"][1]["emission"]["radiance"]["upsampling"] == "pbrt_table");
  CHECK(b["objects"][1]["emission"]["radiance"]["rgb"] == json({17, 12, 4}));
  load_scene_json(b, "t.json");  // a valid Sweep scene
  // The CLI: sweep import --pbrt-colors writes the key; render refuses the flag for a JSON scene.
  std::string dir = sweep::test::temp_dir("pbrt_colors");
  std::ofstream(dir + "/t.pbrt") << src;
  auto r = sweep::test::run_sweep("import " + dir + "/t.pbrt -o " + dir + "/t.json --pbrt-colors");
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir + "/t.json");
  json written = json::parse(in);
  CHECK(written["objects"][0]["material"]["reflectance"]["upsampling"] == "pbrt_table");
  auto bad = sweep::test::run_sweep("render " + dir + "/t.json -o " + dir + "/x.exr --pbrt-colors");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("--pbrt-colors") != std::string::npos);
}
