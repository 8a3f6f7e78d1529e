// Texture "image": a bitmap read with OpenImageIO, bilinearly filtered in uv.
//   {"texture": "image", "file": "wood.png", "encoding": "srgb" | "linear", "wrap": "repeat",
//    "scale": 1}
// `encoding`: how the file's values map to linear sRGB (default "srgb" for 8/16-bit formats such
// as PNG and JPEG, "linear" for EXR/HDR). `wrap`: repeat | clamp | mirror. `scale` multiplies
// the linear RGB. uv (0,0) is the image's bottom-left corner, (1,1) its top-right. A one- or
// two-channel image is grey. Each texel's RGB is upsampled to a sigmoid spectrum once at load
// (reflectances clamped to [0,1]; unbounded values scaled as make_rgb_unbounded does), and the
// four nearest texels' spectra are blended at the sampled wavelengths.

#include "renderer/color.h"
#include "renderer/image_io.h"
#include "renderer/rgb2spec_refine.h"
#include "renderer/rgb_to_spectrum.h"
#include "renderer/base/texture.h"

namespace sweep {
namespace {

enum class Wrap { Repeat, Clamp, Mirror };

float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

class ImageTexture final : public SpectrumTexture {
 public:
  ImageTexture(const Image& img, bool srgb, Wrap wrap, float scale, SpectrumKind kind)
      : w_(img.width), h_(img.height), wrap_(wrap) {
    texels_.resize(size_t(w_) * h_);
    std::vector<Vec3> bounded(texels_.size(), Vec3{0, 0, 0});  // each texel's RGB in [0, 1]
    const int nc = img.nchannels();
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        Vec3 rgb;
        for (int c = 0; c < 3; ++c) {
          float v = img.at(x, y, nc >= 3 ? c : 0);
          if (srgb) v = srgb_to_linear(v);
          v *= scale;
          rgb[c] = std::isfinite(v) ? std::max(0.f, v) : 0.f;
        }
        Texel& t = texels_[size_t(y) * w_ + x];
        float m = std::max({rgb.x, rgb.y, rgb.z});
        if (kind == SpectrumKind::Albedo) {
          for (int c = 0; c < 3; ++c) rgb[c] = std::min(rgb[c], 1.f);
          t.scale = 1;
          bounded[size_t(y) * w_ + x] = rgb;
          max_ = std::max(max_, std::min(m, 1.f));
        } else {
          t.scale = 2 * m;
          if (m > 0) bounded[size_t(y) * w_ + x] = rgb / t.scale;
          max_ = std::max(max_, m);
        }
      }
    // Each distinct texel value fitted exactly once (renderer/rgb2spec_refine.h).
    std::vector<SigmoidPolynomial> polys = rgb_to_sigmoid_many(bounded);
    for (size_t i = 0; i < texels_.size(); ++i)
      if (kind == SpectrumKind::Albedo || texels_[i].scale > 0) texels_[i].poly = polys[i];
  }

  SampledSpectrum evaluate(const TextureContext& tc, const SampledWavelengths& w) const override {
    // Texel centres sit at half-integer coordinates.
    float fx = tc.uv.x * w_ - 0.5f, fy = (1 - tc.uv.y) * h_ - 0.5f;
    int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    float tx = fx - x0, ty = fy - y0;
    SampledSpectrum s(0.f);
    const float wts[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
    for (int k = 0; k < 4; ++k) {
      if (wts[k] == 0) continue;
      const Texel& t = texel(x0 + (k & 1), y0 + (k >> 1));
      for (int i = 0; i < kNumWavelengths; ++i) s[i] += wts[k] * t.scale * t.poly(w.lambda[i]);
    }
    return s;
  }
  float max_value() const override { return max_; }

 private:
  struct Texel {
    SigmoidPolynomial poly{0, 0, -std::numeric_limits<float>::infinity()};  // zero everywhere
    float scale = 0;
  };
  static int wrap_index(int i, int n, Wrap wrap) {
    switch (wrap) {
      case Wrap::Clamp: return std::clamp(i, 0, n - 1);
      case Wrap::Mirror: {
        int m = ((i % (2 * n)) + 2 * n) % (2 * n);
        return m < n ? m : 2 * n - 1 - m;
      }
      default: return ((i % n) + n) % n;
    }
  }
  const Texel& texel(int x, int y) const {
    return texels_[size_t(wrap_index(y, h_, wrap_)) * w_ + wrap_index(x, w_, wrap_)];
  }
  int w_, h_;
  Wrap wrap_;
  std::vector<Texel> texels_;
  float max_ = 0;
};

TextureRegistry::Registration reg("image", [](Params& p, SpectrumKind kind) -> std::unique_ptr<SpectrumTexture> {
  if (kind == SpectrumKind::Illuminant) p.fail("texture", "image textures are for material parameters, not emission");
  std::string file = p.get_file("file");
  bool srgb = p.get_enum("encoding", {"srgb", "linear"}, stores_linear_values(file) ? "linear" : "srgb") == "srgb";
  std::string wrap = p.get_enum("wrap", {"repeat", "clamp", "mirror"}, "repeat");
  float scale = p.get_float("scale", 1.0, Range::non_negative());
  Image img = read_scene_image(p, "file");
  Wrap w = wrap == "clamp" ? Wrap::Clamp : wrap == "mirror" ? Wrap::Mirror : Wrap::Repeat;
  return std::make_unique<ImageTexture>(img, srgb, w, scale, kind);
});

}  // namespace
}  // namespace sweep
