// Image and checker textures: lookups (texel centres, wrap modes, sRGB decoding) and a textured
// quad under uniform light rendering the texture's mean.
#include <catch2/catch.hpp>

#include "renderer/image_io.h"
#include "renderer/base/texture.h"
#include "tests/renderer/materials/bsdf_util.h"

using namespace sweep;
using namespace sweep::test;

namespace {

TexturePtr texture_from(const json& j, SpectrumKind kind = SpectrumKind::Albedo) {
  json holder = {{"t", j}};
  Params p(holder, "", "");
  return parse_spectrum_texture(p, "t", kind);
}
float value_at(const TexturePtr& t, float u, float v) {
  return t->evaluate(TextureContext{{}, {u, v}}, wavelengths_at(550)).average();
}
float srgb_decode(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

// A quad exactly filling a pinhole camera's square view (fov = 2 atan(1/3) at distance 3), lit by
// a uniform environment of radiance 1: each pixel shows the reflectance.
json textured_quad(const json& reflectance, int res) {
  return {
      {"film", {{"resolution", {res, res}}}},
      {"integrator", {{"type", "path"}, {"max_depth", 2}}},
      {"camera", {{"type", "pinhole"}, {"fov", 2 * std::atan(1.0 / 3) * 180 / kPiD},
                  {"look_at", {{"eye", {0, 0, 3}}, {"target", {0, 0, 0}}}}}},
      {"lights", {{{"type", "environment"}, {"radiance", {1, 1, 1}}}}},
      {"objects", {{{"name", "quad"},
                    {"shape", {{"type", "quad"}, {"corner", {-1, -1, 0}}, {"edge1", {2, 0, 0}}, {"edge2", {0, 2, 0}}}},
                    {"material", {{"type", "diffuse"}, {"reflectance", reflectance}}}}}},
  };
}

struct Stats {
  double mean = 0, stderr_ = 0;
};
Stats image_mean(const Image& img) {
  double s = 0, s2 = 0;
  int n = img.width * img.height;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double v = luminance(img, x, y);
      s += v;
      s2 += v * v;
    }
  double m = s / n;
  return {m, std::sqrt(std::max(0.0, s2 / n - m * m) / n)};
}

}  // namespace

TEST_CASE("checker texture alternates its two spectra in uv squares", "[texture]") {
  auto t = texture_from({{"texture", "checker"}, {"color0", 0.1}, {"color1", 0.7}, {"scale", 4}});
  CHECK(value_at(t, 0.1f, 0.1f) == Approx(0.1f));
  CHECK(value_at(t, 0.3f, 0.1f) == Approx(0.7f));
  CHECK(value_at(t, 0.3f, 0.3f) == Approx(0.1f));
  CHECK(value_at(t, -0.1f, 0.1f) == Approx(0.7f));  // negative uv continue the pattern
  CHECK(t->max_value() == Approx(0.7f));
  // Existing spellings still give constant textures.
  CHECK(value_at(texture_from(0.4), 0.3f, 0.9f) == Approx(0.4f));
  CHECK(value_at(texture_from({{"rgb", {0.5, 0.5, 0.5}}}), 0.3f, 0.9f) == Approx(0.5f).epsilon(0.01));
}

TEST_CASE("image texture: texel centres, bilinear blend, wrap modes, sRGB decoding", "[texture]") {
  std::string dir = temp_dir("image_texture");
  // 4 × 2 linear greys: row 0 (top) 0.1 0.2 0.3 0.4, row 1 (bottom) 0.5 0.6 0.7 0.8.
  Image img(4, 2, {"R", "G", "B"});
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = 0.1f * (1 + x + 4 * y);
  write_exr(dir + "/grey.exr", img);
  auto tex = [&](const char* wrap) { return texture_from({{"texture", "image"}, {"file", dir + "/grey.exr"}, {"wrap", wrap}}); };
  auto rep = tex("repeat"), clamp = tex("clamp"), mirror = tex("mirror");
  // Grey RGB upsamples to a flat spectrum up to the sigmoid fit (< 0.5 %).
  const double e = 0.005;
  // Texel (x, y) centre at u = (x + ½)/4, v = 1 − (y + ½)/2 (v runs upwards).
  CHECK(value_at(rep, 0.125f, 0.75f) == Approx(0.1).epsilon(e));
  CHECK(value_at(rep, 0.875f, 0.25f) == Approx(0.8).epsilon(e));
  // Halfway between texels 1 and 2 of the top row: their mean.
  CHECK(value_at(rep, 0.5f, 0.75f) == Approx(0.25).epsilon(e));
  // Left edge of the top row: repeat blends with the right end, clamp holds, mirror reflects.
  CHECK(value_at(rep, 0.f, 0.75f) == Approx(0.25).epsilon(e));
  CHECK(value_at(clamp, 0.f, 0.75f) == Approx(0.1).epsilon(e));
  CHECK(value_at(mirror, 0.f, 0.75f) == Approx(0.1).epsilon(e));
  CHECK(value_at(rep, 1.125f, 0.75f) == Approx(value_at(rep, 0.125f, 0.75f)).epsilon(1e-5));
  CHECK(value_at(mirror, 1.125f, 0.75f) == Approx(0.4).epsilon(e));
  CHECK(value_at(clamp, 3.f, -2.f) == Approx(0.8).epsilon(e));

  // An 8-bit PNG is sRGB-encoded by default: the texture holds the decoded value.
  write_png_preview(dir + "/grey.png", img);
  Image png = read_image(dir + "/grey.png");
  auto t8 = texture_from({{"texture", "image"}, {"file", dir + "/grey.png"}, {"wrap", "clamp"}});
  CHECK(value_at(t8, 0.125f, 0.75f) == Approx(srgb_decode(png.at(0, 0, 0))).epsilon(e));
  CHECK(value_at(t8, 0.125f, 0.75f) == Approx(0.1).epsilon(0.03));  // 8-bit quantisation of 0.1
  auto t8lin = texture_from({{"texture", "image"}, {"file", dir + "/grey.png"}, {"encoding", "linear"}});
  CHECK(value_at(t8lin, 0.125f, 0.75f) == Approx(png.at(0, 0, 0)).epsilon(e));
}

TEST_CASE("a textured quad under uniform light renders the texture's mean", "[texture][render]") {
  // Checker of 0.2 / 0.8 in 4 × 4 squares over the quad: mean 0.5 exactly, and each square's
  // inner pixels show its own value.
  Image img = render_scene(*scene_from(textured_quad({{"texture", "checker"}, {"color0", 0.2}, {"color1", 0.8}, {"scale", 4}}, 32)), 16);
  // Squares are exactly 8 × 8 pixels: compare every pixel with its square's value. Residuals are
  // the colour noise (4 wavelengths a sample, D65 environment); their mean must be within 4
  // standard errors plus 0.3 % of the white point.
  double rs = 0, rs2 = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      int i = x / 8, j = 3 - y / 8;
      double r = luminance(img, x, y) - ((i + j) % 2 == 0 ? 0.2 : 0.8);
      rs += r;
      rs2 += r * r;
    }
  double rmean = rs / 1024, rse = std::sqrt(std::max(0.0, rs2 / 1024 - rmean * rmean) / 1024);
  Stats s = image_mean(img);
  INFO("checker quad mean " << s.mean << ", residual " << rmean << " ± " << rse);
  CHECK(std::abs(rmean) <= 4 * rse + 0.003);
  CHECK(s.mean == Approx(0.5).margin(4 * rse + 0.003));
  // The top-left square (u < 0.25, v > 0.75: 0 + 3 odd) is color1, its right neighbour color0;
  // 64 pixels × 16 spp each: 2 % bounds their colour noise.
  auto square_mean = [&](int sx, int sy) {
    double m = 0;
    for (int y = 8 * sy; y < 8 * sy + 8; ++y)
      for (int x = 8 * sx; x < 8 * sx + 8; ++x) m += luminance(img, x, y) / 64;
    return m;
  };
  CHECK(square_mean(0, 0) == Approx(0.8).epsilon(0.02));
  CHECK(square_mean(1, 0) == Approx(0.2).epsilon(0.02));

  // An image texture: the quad's mean is the texels' mean (a repeat-wrapped bilinear texture
  // integrates each texel with equal weight).
  std::string dir = temp_dir("image_texture_quad");
  Image tex(4, 4, {"R", "G", "B"});
  double texel_mean = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      float g = 0.05f + 0.055f * (x + 4 * y);
      for (int c = 0; c < 3; ++c) tex.at(x, y, c) = g;
      texel_mean += g / 16;
    }
  write_exr(dir + "/t.exr", tex);
  Image img2 = render_scene(*scene_from(textured_quad({{"texture", "image"}, {"file", dir + "/t.exr"}}, 32)), 16);
  Stats s2 = image_mean(img2);
  INFO("image quad mean " << s2.mean << " ± " << s2.stderr_ << ", texel mean " << texel_mean);
  // Here pixel-to-pixel spread is mostly the texture itself, not noise: the bound is 1 % for the
  // sigmoid upsampling of greys, the D65 white point and the pixel-grid sampling of the bilinear
  // ramp (32 pixels over 4 texels, box filter).
  CHECK(s2.mean == Approx(texel_mean).epsilon(0.01));
}

TEST_CASE("a texture value remembered in its context is the value evaluate() gives, and is never stale", "[texture]") {
  // SpectrumTexture::at() keeps the last value in the context for a material that reads its
  // texture twice at one shading point. It must return evaluate()'s value, and evaluate again for
  // another texture or when the wavelengths change (in place or another object).
  TexturePtr red = make_constant_texture(make_rgb_albedo({0.8f, 0.1f, 0.1f}));
  TexturePtr checker = texture_from({{"texture", "checker"}, {"color0", 0.2}, {"color1", 0.9}});
  TextureContext tc{{0, 0, 0}, {0.3f, 0.6f}};
  SampledWavelengths w = SampledWavelengths::sample_uniform(0.1f), w2 = SampledWavelengths::sample_uniform(0.6f);
  auto same = [](SampledSpectrum a, SampledSpectrum b) {
    for (int i = 0; i < kNumWavelengths; ++i)
      if (a[i] != b[i]) return false;
    return true;
  };
  CHECK(same(red->at(tc, w), red->evaluate(tc, w)));
  CHECK(same(red->at(tc, w), red->evaluate(tc, w)));  // from the memo
  CHECK(same(checker->at(tc, w), checker->evaluate(tc, w)));  // another texture
  CHECK(same(red->at(tc, w), red->evaluate(tc, w)));  // the memo holds red at w again
  CHECK(same(red->at(tc, w2), red->evaluate(tc, w2)));  // another wavelengths object
  red->at(tc, w);
  SampledWavelengths w3 = w;  // same object changed in place: one secondary wavelength only
  red->at(tc, w3);
  w3.lambda[2] += 50;
  CHECK(same(red->at(tc, w3), red->evaluate(tc, w3)));
  SampledWavelengths w4 = w;
  w4.lambda[2] += 50;
  CHECK(!same(red->evaluate(tc, w), red->evaluate(tc, w4)));  // so the checks above can fail
  // A copy moved to another point does not read the original's memo.
  TextureContext moved = tc;
  moved.uv = {0.45f, 0.6f};  // the neighbouring square (scale 8)
  checker->at(tc, w);
  CHECK(same(checker->at(moved, w), checker->evaluate(moved, w)));
  CHECK(!same(checker->evaluate(tc, w), checker->evaluate(moved, w)));
}
