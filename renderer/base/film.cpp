#include "renderer/base/film.h"

#include "renderer/base/integrator.h"
#include "renderer/plugin.h"
#include "renderer/scene.h"

namespace sweep {

Film::Film(const FilmSettings& settings) : color_space_(settings.color_space) {}

std::vector<std::string> Film::channels(const Integrator& integ) const {
  std::vector<std::string> out;
  if (integ.has_beauty()) out = beauty_channels();
  auto aov = integ.aov_channels();
  out.insert(out.end(), aov.begin(), aov.end());
  return out;
}

bool Film::write_rgb(int x, int y, const PixelAccumulator& acc, Image& image) const {
  if (image.nchannels() <= int(acc.aov_sum().size())) return false;
  Vec3 rgb = acc.xyz.mean_rgb(color_space_, acc.inv_weight_sum());
  image.at(x, y, 0) = rgb.x;
  image.at(x, y, 1) = rgb.y;
  image.at(x, y, 2) = rgb.z;
  return true;
}

void Film::write_aovs(int x, int y, const PixelAccumulator& acc, int first, Image& image) {
  const double inv = acc.inv_aov_weight_sum();
  const auto& sum = acc.aov_sum();
  for (size_t k = 0; k < sum.size(); ++k) image.at(x, y, first + int(k)) = float(sum[k] * inv);
}

std::unique_ptr<Film> make_film(Params& p, const FilmSettings& settings) {
  return make_plugin<FilmRegistry>(p, "film", "rgb", settings);
}

}  // namespace sweep
