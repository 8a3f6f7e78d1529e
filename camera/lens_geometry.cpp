#include "camera/lens_geometry.h"

namespace sweep {

json LensGeometry::describe() const {
  json j = {{"pixel_scale", k}, {"fov_short_axis_deg", 2 * std::atan(0.5f * k * std::min(width, height)) * 180 / kPi},
            {"aperture_radius", aperture_radius}, {"focus_distance", focus_distance}};
  if (focal_length > 0) j["focal_length"] = focal_length;
  if (bokeh) j["bokeh"] = bokeh->describe();
  return j;
}

LensGeometry parse_lens_geometry(Params& p, const FilmGeometry& film, bool needs_aperture) {
  LensGeometry g;
  g.width = film.width;
  g.height = film.height;
  if (p.has("focal_length")) g.focal_length = p.get_float("focal_length", {}, Range::positive());
  if (needs_aperture) g.focus_distance = p.get_float("focus_distance", 1.0, Range::positive());
  if (p.has("fov") && p.has("sensor_width")) p.fail("sensor_width", "give either fov or sensor_width, not both");
  if (p.has("sensor_width")) {
    if (g.focal_length == 0) p.fail("sensor_width", "needs focal_length");
    if (needs_aperture && g.focus_distance <= g.focal_length)
      p.fail("focus_distance", "must exceed the focal length (a real image)");
    float pitch = p.get_float("sensor_width", {}, Range::positive()) / float(film.width);
    // Sensor distance for the focus distance (Gaussian lens formula); a pinhole sits at f.
    float v = needs_aperture ? g.focal_length * g.focus_distance / (g.focus_distance - g.focal_length) : g.focal_length;
    g.k = pitch / v;
  } else {
    float fov = p.get_float("fov", 45.0, {0, 180, true, true});
    g.k = 2 * std::tan(0.5f * fov * kPi / 180) / float(std::min(film.width, film.height));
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
  if (p.has("bokeh")) {
    Params b = p.child("bokeh");
    g.bokeh = make_bokeh(b);
  } else {
    json disc = {{"type", "disc"}};
    Params b(disc, p.file(), p.path_of("bokeh"));
    g.bokeh = make_bokeh(b);
  }
  return g;
}

}  // namespace sweep
