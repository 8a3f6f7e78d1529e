// Camera "thin_lens": a thin lens focused at a fixed distance, its aperture sampled from any bokeh.
//   {"type": "thin_lens", "look_at" | "transform", "fov" | "sensor_width" + "focal_length",
//    "aperture_radius" | "aperture_diameter" | "f_number", "focus_distance": metres,
//    "bokeh": {"type": "disc", ...}, "exposure": 1, "shutter": "box"}
// Ray generation follows the model note: the pinhole direction d = (x_n, y_n, 1) meets the plane in
// focus at P = d·z_f; the ray leaves the lens point O = R·p (p from the bokeh) towards P. A point at
// depth z then blurs into the aperture scaled by R·|1/z − 1/z_f| in normalised film units.
#include "camera/lens_geometry.h"

namespace sweep {
namespace {

class ThinLens final : public Camera {
 public:
  ThinLens(Params& p, const FilmGeometry& film) {
    c2w_ = parse_camera_to_world(p);
    w2c_ = c2w_.inverse();
    g_ = parse_lens_geometry(p, film, true);
    T_ = parse_exposure(p);
  }
  std::optional<CameraRay> generate_ray(const CameraSample& s) const override {
    Vec3 d = g_.film_direction(s.film, g_.k);
    BokehSample b = g_.bokeh->sample(s.lens);
    Vec3 focus = d * g_.focus_distance;
    Vec3 o{b.p.x * g_.aperture_radius, b.p.y * g_.aperture_radius, 0};
    Ray r{c2w_.point(o), normalize(c2w_.vector(focus - o)), std::numeric_limits<float>::infinity(), s.time};
    return CameraRay{r, b.weight};
  }
  float exposure() const override { return T_; }
  json describe() const override {
    json j = g_.describe();
    j["type"] = "thin_lens";
    j["exposure"] = T_;
    j["camera_to_world"] = c2w_.m;
    return j;
  }
  const Affine& world_to_camera() const override { return w2c_; }

 private:
  Affine c2w_, w2c_;
  LensGeometry g_;
  float T_ = 1;
};

CameraRegistry::Registration reg("thin_lens", [](Params& p, const FilmGeometry& f) { return std::make_unique<ThinLens>(p, f); });

}  // namespace
}  // namespace sweep
