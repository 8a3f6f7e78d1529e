// The geometry a lens camera shares: film scale, aperture, focus and bokeh, read from the scene.
//   "fov": degrees along the film's shorter axis                       } one of these two
//   "sensor_width": metres along the film width, with "focal_length"   }
//   "focal_length": metres (needed for f_number and sensor_width)
//   "aperture_radius" | "aperture_diameter": metres, or "f_number" (D = f/N)
//   "focus_distance": metres along the optical axis (default: 1)
//   "bokeh": {"type": "disc" | "bowl" | "clipped_bowl" | ...} (default disc)
#pragma once
#include <memory>

#include "camera/bokeh.h"
#include "camera/camera.h"

namespace sweep {

struct LensGeometry {
  int width = 0, height = 0;
  // Normalised film coordinate per pixel at the reference sensor distance: x_n = (x_px − W/2)·k.
  float k = 0;
  float focal_length = 0;  // 0 if not given
  float aperture_radius = 0;
  float focus_distance = 1;
  std::unique_ptr<Bokeh> bokeh;

  // Normalised direction (x_n, y_n, 1) of a raster point, +y up.
  Vec3 film_direction(Vec2 raster, float k_scale) const {
    return {(raster.x - 0.5f * width) * k_scale, -(raster.y - 0.5f * height) * k_scale, 1.f};
  }
  json describe() const;
};

// `needs_aperture`: false for the pinhole, which reads only the film scale.
LensGeometry parse_lens_geometry(Params& p, const FilmGeometry& film, bool needs_aperture);

}  // namespace sweep
