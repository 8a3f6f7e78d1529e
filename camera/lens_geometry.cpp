#include "camera/lens_geometry.h"

namespace sweep {

LensGeometry parse_lens_geometry(Params& p, const FilmGeometry& film, bool needs_aperture) {
  LensGeometry g;
  g.width = film.width;
  g.height = film.height;
  if (p.has("focal_length")) g.focal_length = p.get_float("focal_length", {}, Range::positive());
  if (p.has("fov") && p.has("sensor_width")) p.fail("sensor_width", "give either fov or sensor_width, not both");
  if (p.has("sensor_width")) {
    if (g.focal_length == 0) p.fail("sensor_width", "needs focal_length");
    g.pixel_pitch = p.get_float("sensor_width", {}, Range::positive()) / float(film.width);
  } else {
    float fov = p.get_float("fov", 45.0, {0, 180, true, true});
    g.fov_scale = 2 * std::tan(0.5f * fov * kPi / 180) / float(std::min(film.width, film.height));
  }
  if (!needs_aperture) return g;
  int given = int(p.has("aperture_radius")) + int(p.has("aperture_diameter")) + int(p.has("f_number"));
  if (given > 1) p.fail("aperture_radius", "give one of aperture_radius, aperture_diameter, f_number");
  if (p.has("aperture_radius")) g.aperture_radius = p.get_float("aperture_radius", {}, Range::non_negative());
  else if (p.has("aperture_diameter")) g.aperture_radius = 0.5f * p.get_float("aperture_diameter", {}, Range::non_negative());
  else if (p.has("f_number")) {
    if (g.focal_length == 0) p.fail("f_number", "needs focal_length");
    g.aperture_radius = 0.5f * g.focal_length / p.get_float("f_number", {}, Range::positive());
  }
  json disc = {{"type", "disc"}};
  Params b = p.has("bokeh") ? p.child("bokeh") : Params(disc, p.file(), p.path_of("bokeh"));
  g.bokeh = make_bokeh(b);
  return g;
}

}  // namespace sweep
