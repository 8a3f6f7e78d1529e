#include "renderer/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>

#include "renderer/error.h"

namespace sweep {
namespace fs = std::filesystem;

int Image::channel_index(const std::string& name) const {
  for (size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return int(i);
  return -1;
}

std::vector<float> Image::plane(int c) const {
  std::vector<float> p(size_t(width) * height);
  for (size_t i = 0; i < p.size(); ++i) p[i] = data[i * channels.size() + c];
  return p;
}

void Image::set_plane(int c, const std::vector<float>& p) {
  for (size_t i = 0; i < p.size(); ++i) data[i * channels.size() + c] = p[i];
}

AtomicOutput::AtomicOutput(std::string final_path) : final_(std::move(final_path)) {
  static std::atomic<int> counter{0};
  fs::path f(final_);
  fs::path dir = f.has_parent_path() ? f.parent_path() : fs::path(".");
  temp_ = (dir / ("." + f.stem().string() + ".tmp" + std::to_string(getpid()) + "_" +
                  std::to_string(counter++) + f.extension().string()))
              .string();
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicOutput::commit() {
  std::error_code ec;
  fs::rename(temp_, final_, ec);
  if (ec) throw InputError(final_ + ": cannot write output: " + ec.message());
  committed_ = true;
}

Image read_image(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image img(spec.width, spec.height, spec.channelnames);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.data.data()))
    throw InputError(path + ": cannot read image: " + in->geterror());
  for (const auto& p : spec.extra_attribs) {
    std::string name = p.name().string();
    if (p.type() == OIIO::TypeDesc::STRING) img.metadata[name] = std::string(p.get_string());
    else if (p.type() == OIIO::TypeDesc::INT) img.metadata[name] = p.get_int();
    else if (p.type() == OIIO::TypeDesc::FLOAT) img.metadata[name] = p.get_float();
    else if (p.type() == OIIO::TypeDesc::DOUBLE) img.metadata[name] = double(p.get_float());
    else if (p.type().basetype == OIIO::TypeDesc::FLOAT && p.type().aggregate == 1 && p.type().arraylen > 0) {
      const float* f = (const float*)p.data();
      img.metadata[name] = std::vector<float>(f, f + p.type().arraylen);
    }
  }
  in->close();
  return img;
}

static void add_metadata(OIIO::ImageSpec& spec, const nlohmann::json& md) {
  for (auto it = md.begin(); it != md.end(); ++it) {
    const auto& v = it.value();
    if (v.is_string()) spec.attribute(it.key(), v.get<std::string>());
    else if (v.is_number_integer()) spec.attribute(it.key(), int(v.get<long long>()));
    else if (v.is_number()) spec.attribute(it.key(), float(v.get<double>()));
    else if (v.is_boolean()) spec.attribute(it.key(), int(v.get<bool>()));
    else if (v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); })) {
      std::vector<float> f;
      for (auto& e : v) f.push_back(e.get<float>());
      spec.attribute(it.key(), OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, int(f.size())), f.data());
    } else spec.attribute(it.key(), v.dump());
  }
}

void write_exr(const std::string& path, const Image& img, PixelType type) {
  AtomicOutput out(path);
  OIIO::ImageSpec spec(img.width, img.height, img.nchannels(),
                       type == PixelType::Half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  spec.channelnames = img.channels;
  spec.attribute("compression", "zip");
  add_metadata(spec, img.metadata);
  auto o = OIIO::ImageOutput::create(out.temp_path());
  if (!o || !o->open(out.temp_path(), spec))
    throw InputError(path + ": cannot write EXR: " + OIIO::geterror());
  if (!o->write_image(OIIO::TypeDesc::FLOAT, img.data.data()))
    throw InputError(path + ": cannot write EXR: " + o->geterror());
  o->close();
  out.commit();
}

static float srgb_encode(float v) {
  v = std::clamp(v, 0.f, 1.f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

void write_png_preview(const std::string& path, const Image& rgb, float exposure) {
  AtomicOutput out(path);
  int r = rgb.channel_index("R"), g = rgb.channel_index("G"), b = rgb.channel_index("B");
  if (r < 0 || g < 0 || b < 0) r = g = b = 0;  // grey image: replicate the first channel
  float scale = std::exp2(exposure);
  std::vector<unsigned char> px(size_t(rgb.width) * rgb.height * 3);
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      const int cs[3] = {r, g, b};
      for (int c = 0; c < 3; ++c) {
        float v = rgb.at(x, y, cs[c]) * scale;
        if (!std::isfinite(v)) v = 0;
        px[(size_t(y) * rgb.width + x) * 3 + c] = (unsigned char)std::lround(srgb_encode(v) * 255.f);
      }
    }
  OIIO::ImageSpec spec(rgb.width, rgb.height, 3, OIIO::TypeDesc::UINT8);
  auto o = OIIO::ImageOutput::create(out.temp_path());
  if (!o || !o->open(out.temp_path(), spec)) throw InputError(path + ": cannot write PNG: " + OIIO::geterror());
  o->write_image(OIIO::TypeDesc::UINT8, px.data());
  o->close();
  out.commit();
}

}  // namespace sweep
