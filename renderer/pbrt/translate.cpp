// The translator's state machine: pbrt-v4's graphics state (src/pbrt/scene.cpp, BasicSceneBuilder,
// read for the semantics) replayed over the directive list, emitting Sweep JSON. Materials,
// textures and spectra are in translate_materials.cpp, shapes in translate_shapes.cpp.
#include "renderer/pbrt/translate.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "renderer/error.h"
#include "renderer/pbrt/shapes.h"
#include "renderer/pbrt/transform.h"
#include "renderer/pbrt/translate_internal.h"

namespace sweep::pbrt {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxAttributeDepth = 4096;

json matrix_json(const Mat4& m) {
  json a = json::array();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) a.push_back(m.m[i][j]);
  return a;
}

struct GState {
  Mat4 ctm[2] = {Mat4::identity(), Mat4::identity()};
  int active = 3;  // bit 0: the start transform, bit 1: the end transform
  bool reverse = false;
  json material = {{"type", "diffuse"}, {"reflectance", 0.5}};  // pbrt-v4's default material
  std::string material_name;                                       // set by NamedMaterial
  json area;                                                       // emission, null when none
  std::map<std::string, std::vector<Param>> attrs;                 // Attribute "shape" ... by category
};

class Translator {
 public:
  explicit Translator(const ImportOptions& o) : o_(o) {}

  ImportResult run(const std::vector<Directive>& ds) {
    stack_.emplace_back();
    for (const Directive& d : ds) directive(d);
    if (!world_) fail_at(ds.empty() ? Loc{o_.file_for_messages} : ds.back().loc, "no WorldBegin: the scene has no world block");
    if (object_) fail_at(object_loc_, "ObjectBegin \"" + *object_ + "\" without ObjectEnd");
    for (auto& [name, at] : named_refs_)
      if (!materials_.contains(name)) fail_at(at, "NamedMaterial \"" + name + "\" is never defined");
    ImportResult r;
    r.scene = {{"_comment", "Imported from a pbrt-v4 scene by sweep import; see docs/pbrt-import.md"}};
    r.scene["film"] = film_;
    r.scene["sampler"] = sampler_;
    r.scene["integrator"] = integrator_;
    r.scene["camera"] = camera_;
    if (!materials_.empty()) r.scene["materials"] = materials_;
    if (!lights_.empty()) r.scene["lights"] = lights_;
    r.scene["objects"] = objects_;
    r.report = std::move(rows_);
    return r;
  }

 private:
  GState& gs() { return stack_.back(); }

  std::vector<Param> inherited(const std::string& category) {
    auto it = gs().attrs.find(category);
    return it == gs().attrs.end() ? std::vector<Param>{} : it->second;
  }

  void apply(const Mat4& t, const Directive& d, bool replace = false) {
    for (int i = 0; i < 2; ++i)
      if (gs().active & (1 << i)) gs().ctm[i] = replace ? t : gs().ctm[i] * t;
    rows_.push_back({d.loc, d.name, "", Status::Translated, ""});
  }

  void need_world(const Directive& d, bool inside) {
    if (inside && !world_) fail_at(d.loc, d.name + " before WorldBegin");
    if (!inside && world_) fail_at(d.loc, d.name + " inside the world block");
  }

  void directive(const Directive& d) {
    const std::string& n = d.name;
    if (n == "Translate") apply(Mat4::translate(d.nums[0], d.nums[1], d.nums[2]), d);
    else if (n == "Scale") apply(Mat4::scale(d.nums[0], d.nums[1], d.nums[2]), d);
    else if (n == "Rotate") apply(Mat4::rotate(d.nums[0], d.nums[1], d.nums[2], d.nums[3]), d);
    else if (n == "LookAt") {
      auto m = Mat4::look_at(d.nums.data());
      if (!m) fail_at(d.loc, "LookAt: the up vector is parallel to the viewing direction (or eye = target)");
      apply(*m, d);
    } else if (n == "Transform") apply(Mat4::from_pbrt(d.nums.data()), d, true);
    else if (n == "ConcatTransform") apply(Mat4::from_pbrt(d.nums.data()), d);
    else if (n == "Identity") apply(Mat4::identity(), d, true);
    else if (n == "CoordinateSystem") {
      named_[d.strs[0]] = {gs().ctm[0], gs().ctm[1]};
      rows_.push_back({d.loc, n, "", Status::Translated, ""});
    } else if (n == "CoordSysTransform") {
      auto it = named_.find(d.strs[0]);
      if (it == named_.end()) fail_at(d.loc, "no coordinate system named \"" + d.strs[0] + "\"");
      gs().ctm[0] = it->second.first;
      gs().ctm[1] = it->second.second;
      rows_.push_back({d.loc, n, "", Status::Translated, ""});
    } else if (n == "ReverseOrientation") {
      gs().reverse = !gs().reverse;
      rows_.push_back({d.loc, n, "", Status::Translated, ""});
    } else if (n == "ActiveTransform") {
      const std::string& w = d.strs[0];
      if (w == "StartTime") gs().active = 1;
      else if (w == "EndTime") gs().active = 2;
      else if (w == "All") gs().active = 3;
      else fail_at(d.loc, "ActiveTransform " + w + ": expected StartTime, EndTime or All");
      rows_.push_back({d.loc, n + " " + w, "", Status::Translated, ""});
    } else if (n == "TransformTimes") {
      need_world(d, false);
      if (!(d.nums[0] < d.nums[1])) fail_at(d.loc, "TransformTimes: the start time must be before the end time");
      t0_ = d.nums[0];
      t1_ = d.nums[1];
      rows_.push_back({d.loc, n, "", Status::Translated, "keyframe times"});
    } else if (n == "AttributeBegin" || n == "TransformBegin") {
      if (stack_.size() >= kMaxAttributeDepth) fail_at(d.loc, n + " nested deeper than " + std::to_string(kMaxAttributeDepth));
      stack_.push_back(gs());
      kinds_.push_back(n == "AttributeBegin" ? 'A' : 'T');
      rows_.push_back({d.loc, n, "", Status::Translated, ""});
    } else if (n == "AttributeEnd" || n == "TransformEnd") {
      if (stack_.size() <= 1 || kinds_.back() == 'O') fail_at(d.loc, "unmatched " + n);
      if (n == "TransformEnd") {
        // Only the transform is restored.
        GState top = gs();
        stack_.pop_back();
        top.ctm[0] = gs().ctm[0];
        top.ctm[1] = gs().ctm[1];
        top.active = gs().active;
        gs() = top;
      } else {
        stack_.pop_back();
      }
      kinds_.pop_back();
      rows_.push_back({d.loc, n, "", Status::Translated, ""});
    } else if (n == "Attribute") {
      const std::string& cat = d.strs[0];
      if (cat != "shape" && cat != "light" && cat != "material" && cat != "medium" && cat != "texture")
        fail_at(d.loc, "Attribute \"" + cat + "\": expected shape, light, material, medium or texture");
      auto& list = gs().attrs[cat];
      for (const Param& p : d.params) {
        std::erase_if(list, [&](const Param& q) { return q.name == p.name; });
        list.push_back(p);
      }
      rows_.push_back({d.loc, n + " \"" + cat + "\"", "", Status::Translated, "defaults for later directives"});
    } else if (n == "WorldBegin") {
      need_world(d, false);
      world_ = true;
      world_begin(d);
      gs().ctm[0] = gs().ctm[1] = Mat4::identity();
      named_["world"] = {Mat4::identity(), Mat4::identity()};
      rows_.push_back({d.loc, n, "", Status::Translated, ""});
    } else if (n == "WorldEnd") {
      rows_.push_back({d.loc, n, "", Status::Translated, ""});
    } else if (n == "Camera") camera(d);
    else if (n == "Film") film(d);
    else if (n == "PixelFilter") filter(d);
    else if (n == "Sampler") sampler(d);
    else if (n == "Integrator") integrator(d);
    else if (n == "Accelerator") {
      Args a(d, {}, rows_, n + " \"" + d.strs[0] + "\"");
      a.directive_status(Status::Translated, "no effect on the image: Sweep builds Embree's BVH");
      for (const Param& p : d.params) a.note(p.name, Status::Translated, "no effect on the image");
      a.finish();
    } else if (n == "ColorSpace") {
      rows_.push_back({d.loc, n + " \"" + d.strs[0] + "\"", "", d.strs[0] == "srgb" ? Status::Translated : Status::Ignored,
                       d.strs[0] == "srgb" ? "" : "only srgb: RGB values read as linear sRGB"});
    } else if (n == "Option") {
      rows_.push_back({d.loc, n, d.params[0].type + " " + d.params[0].name, Status::Ignored, "rendering options are not scene content"});
    } else if (n == "MakeNamedMedium" || n == "MediumInterface") {
      rows_.push_back({d.loc, n, "", Status::Ignored, "Sweep has no participating media"});
    } else if (n == "Material") {
      need_world(d, true);
      Args a(d, inherited("material"), rows_, n + " \"" + d.strs[0] + "\"");
      gs().material = translate_material(a, d.strs[0], tex_, o_);
      gs().material_name.clear();
      a.finish();
    } else if (n == "MakeNamedMaterial") {
      need_world(d, true);
      Args a(d, inherited("material"), rows_, n + " \"" + d.strs[0] + "\"");
      std::string type = a.get_string("type", "");
      if (!a.has("type")) a.fail("type", "MakeNamedMaterial needs \"string type\"");
      if (materials_.contains(d.strs[0])) fail_at(d.loc, "named material \"" + d.strs[0] + "\" defined twice");
      materials_[d.strs[0]] = translate_material(a, type, tex_, o_);
      a.finish();
    } else if (n == "NamedMaterial") {
      need_world(d, true);
      gs().material_name = d.strs[0];
      named_refs_.emplace(d.strs[0], d.loc);
      rows_.push_back({d.loc, n + " \"" + d.strs[0] + "\"", "", Status::Translated, ""});
    } else if (n == "Texture") {
      need_world(d, true);
      Args a(d, inherited("texture"), rows_, n + " \"" + d.strs[0] + "\" \"" + d.strs[2] + "\"");
      translate_texture(a, tex_, o_);
      a.finish();
    } else if (n == "AreaLightSource") area_light(d);
    else if (n == "LightSource") light(d);
    else if (n == "Shape") shape(d);
    else if (n == "ObjectBegin") {
      need_world(d, true);
      if (object_) fail_at(d.loc, "ObjectBegin inside ObjectBegin \"" + *object_ + "\"");
      if (instances_.contains(d.strs[0])) fail_at(d.loc, "object \"" + d.strs[0] + "\" defined twice");
      if (stack_.size() >= kMaxAttributeDepth) fail_at(d.loc, "ObjectBegin nested deeper than " + std::to_string(kMaxAttributeDepth));
      stack_.push_back(gs());
      kinds_.push_back('O');
      object_ = d.strs[0];
      object_loc_ = d.loc;
      instances_[d.strs[0]];
      rows_.push_back({d.loc, n + " \"" + d.strs[0] + "\"", "", Status::Translated, ""});
    } else if (n == "ObjectEnd") {
      if (!object_ || kinds_.empty() || kinds_.back() != 'O') fail_at(d.loc, "ObjectEnd without ObjectBegin");
      stack_.pop_back();
      kinds_.pop_back();
      object_.reset();
      rows_.push_back({d.loc, n, "", Status::Translated, ""});
    } else if (n == "ObjectInstance") {
      need_world(d, true);
      if (object_) fail_at(d.loc, "ObjectInstance inside an object definition");
      auto it = instances_.find(d.strs[0]);
      if (it == instances_.end()) fail_at(d.loc, "no object named \"" + d.strs[0] + "\"");
      for (const ShapeRecord& r : it->second) emit(r, gs().ctm);
      rows_.push_back({d.loc, n + " \"" + d.strs[0] + "\"", "", Status::Translated,
                       std::to_string(it->second.size()) + " shapes copied with the instance's transform"});
    } else {
      rows_.push_back({d.loc, n, "", Status::Ignored, "outside the supported subset"});
    }
  }

  void camera(const Directive& d) {
    need_world(d, false);
    Args a(d, {}, rows_, "Camera \"" + d.strs[0] + "\"");
    camera_from_world_ = gs().ctm[0];
    auto w0 = gs().ctm[0].inverse(), w1 = gs().ctm[1].inverse();
    if (!w0 || !w1 || !w0->affine()) fail_at(d.loc, "the camera transform is not invertible or not affine");
    named_["camera"] = {*w0, *w1};
    if (gs().ctm[0] != gs().ctm[1]) a.directive_status(Status::Approximated, "a moving camera held at its start transform");
    if (d.strs[0] != "perspective") a.directive_status(Status::Approximated, "camera \"" + d.strs[0] + "\" rendered as perspective");
    fov_ = a.get_float("fov", 90);
    if (!(fov_ > 0 && fov_ < 180)) a.fail("fov", "must lie in (0, 180) degrees");
    lens_radius_ = a.get_float("lensradius", 0);
    focal_distance_ = a.get_float("focaldistance", 1e6);  // pbrt-v4 cameras.cpp
    if (lens_radius_ < 0) a.fail("lensradius", "must be >= 0");
    if (!(focal_distance_ > 0)) a.fail("focaldistance", "must be > 0");
    shutter_open_ = a.get_float("shutteropen", 0);
    shutter_close_ = a.get_float("shutterclose", 1);
    if (shutter_close_ < shutter_open_) a.fail("shutterclose", "before shutteropen");
    if (a.has("screenwindow")) {
      auto sw = a.get_numbers("screenwindow");
      a.note("screenwindow", Status::Ignored, "Sweep's film is centred with fov on the shorter axis");
    }
    if (a.has("frameaspectratio")) a.note("frameaspectratio", Status::Ignored, "the aspect ratio is the film's");
    camera_loc_ = d.loc;
    have_camera_ = true;
    a.finish();
  }

  void film(const Directive& d) {
    need_world(d, false);
    Args a(d, {}, rows_, "Film \"" + d.strs[0] + "\"");
    const std::string& t = d.strs[0];
    if (t != "rgb" && t != "spectral") a.directive_status(Status::Approximated, "film \"" + t + "\" as rgb");
    xres_ = a.get_int("xresolution", 1280);
    yres_ = a.get_int("yresolution", 720);
    if (xres_ < 1 || yres_ < 1 || xres_ > 65536 || yres_ > 65536) a.fail("xresolution", "resolution must lie in 1-65536");
    film_type_ = t == "spectral" ? "spectral" : "rgb";
    if (a.has("cropwindow")) {
      auto c = a.get_numbers("cropwindow");
      if (c.size() != 4) a.fail("cropwindow", "expected four numbers");
      if (!(c[0] == 0 && c[1] == 1 && c[2] == 0 && c[3] == 1))
        a.note("cropwindow", Status::Ignored, "Sweep renders the whole film (crop the image afterwards)");
    }
    if (a.has("pixelbounds")) a.note("pixelbounds", Status::Ignored, "Sweep renders the whole film");
    if (a.has("filename")) a.note("filename", Status::Ignored, "the output file is the command line's");
    half_ = a.get_bool("savefp16", true);  // pbrt-v4's default for rgb films
    iso_ = a.get_float("iso", 100);
    if (a.get_string("sensor", "cie1931") != "cie1931") a.note("sensor", Status::Approximated, "the CIE 1931 observer");
    if (a.get_float("whitebalance", 0) != 0) a.note("whitebalance", Status::Ignored, "no white balance");
    double mc = a.get_float("maxcomponentvalue", INFINITY);
    if (std::isfinite(mc)) a.note("maxcomponentvalue", Status::Ignored, "Sweep does not clamp samples");
    if (t == "spectral") {
      buckets_ = a.get_int("nbuckets", 16);
      lmin_ = a.get_float("lambdamin", 360);
      lmax_ = a.get_float("lambdamax", 830);
    }
    if (a.has("diagonal")) a.note("diagonal", Status::Ignored, "only realistic cameras use the film diagonal");
    film_loc_ = d.loc;
    a.finish();
  }

  void filter(const Directive& d) {
    need_world(d, false);
    Args a(d, {}, rows_, "PixelFilter \"" + d.strs[0] + "\"");
    filter_ = make_filter(a, d.strs[0]);
    have_filter_ = true;
    a.finish();
  }

  // pbrt-v4 filters.cpp: gaussian radius 1.5, sigma 0.5; box radius 0.5; triangle radius 2;
  // mitchell 2; sinc 4.
  json make_filter(Args& a, const std::string& t) {
    auto radius = [&](double def) {
      double x = a.get_float("xradius", def), y = a.get_float("yradius", def);
      if (x != y) a.note("yradius", Status::Approximated, "Sweep's filters have one radius for both axes: xradius used");
      if (!(x > 0)) a.fail("xradius", "must be > 0");
      return x;
    };
    // Sweep has pbrt-v4's filter definitions (renderer/pixel_filter.h), all separable on a square
    // support like pbrt's.
    if (t == "gaussian") {
      double r = radius(1.5), s = a.get_float("sigma", 0.5);
      return {{"type", "gaussian_pbrt"}, {"radius", r}, {"sigma", s}};
    }
    if (t == "box") return {{"type", "box"}, {"radius", radius(0.5)}};
    if (t == "triangle") return {{"type", "tent"}, {"radius", radius(2)}};
    if (t == "mitchell") {
      double r = radius(2);
      return {{"type", "mitchell"}, {"radius", r}, {"b", a.get_float("B", 1.0 / 3)}, {"c", a.get_float("C", 1.0 / 3)}};
    }
    if (t == "sinc") {
      double r = radius(4);
      return {{"type", "lanczos"}, {"radius", r}, {"tau", a.get_float("tau", 3)}};
    }
    a.directive_status(Status::Approximated, "filter \"" + t + "\" as pbrt's Gaussian (radius 1.5, sigma 0.5)");
    return {{"type", "gaussian_pbrt"}, {"radius", 1.5}, {"sigma", 0.5}};
  }

  void sampler(const Directive& d) {
    need_world(d, false);
    Args a(d, {}, rows_, "Sampler \"" + d.strs[0] + "\"");
    spp_ = a.get_int("pixelsamples", 16);
    if (spp_ < 1) a.fail("pixelsamples", "must be >= 1");
    if (a.has("seed")) seed_ = a.get_int("seed", 0);
    if (seed_ < 0) a.fail("seed", "must be >= 0");
    for (const char* p : {"randomization", "jitter", "xsamples", "ysamples", "dimensions"})
      if (a.has(p)) a.note(p, Status::Ignored, "Sweep's sampler is fixed");
    a.directive_status(Status::Approximated, "Sweep's Owen-scrambled Sobol' (same estimate, different noise)");
    sampler_loc_ = d.loc;
    a.finish();
  }

  void integrator(const Directive& d) {
    need_world(d, false);
    Args a(d, {}, rows_, "Integrator \"" + d.strs[0] + "\"");
    const std::string& t = d.strs[0];
    max_depth_ = a.get_int("maxdepth", 5);
    if (max_depth_ < 1) {
      a.note("maxdepth", Status::Approximated, "Sweep's max_depth is at least 1");
      max_depth_ = 1;
    }
    if (t == "volpath") a.directive_status(Status::Translated, "as path: Sweep has no media (the subset has none)");
    else if (t != "path") a.directive_status(Status::Approximated, "integrator \"" + t + "\" as Sweep's path tracer");
    if (a.has("lightsampler")) a.note("lightsampler", Status::Approximated, "Sweep chooses lights by power (same estimate)");
    if (a.has("regularize")) a.note("regularize", Status::Ignored, "no path regularisation");
    a.finish();
  }

  // Everything before the world block is known now: the camera, film, sampler and integrator.
  void world_begin(const Directive& d) {
    if (!have_camera_) rows_.push_back({d.loc, "Camera (default)", "", Status::Translated, "pbrt's default perspective camera, fov 90"});
    if (!have_filter_) {
      Directive fake;
      fake.name = "PixelFilter";
      fake.loc = d.loc;
      Args a(fake, {}, rows_, "PixelFilter (default \"gaussian\")");
      filter_ = make_filter(a, "gaussian");
      a.finish();
    }
    double T = shutter_close_ - shutter_open_;
    exposure_ = T > 0 ? T : 1;
    centre_ = (shutter_open_ + shutter_close_) / 2;
    if (!(T > 0)) rows_.push_back({camera_loc_, "Camera", "float shutterclose", Status::Approximated, "a zero exposure as 1 s without motion"});
    // pbrt's PixelSensor scales the image by exposure time × ISO / 100 (film.cpp): folded into
    // every emitter, which scales the image identically.
    imaging_ratio_ = (T > 0 ? T : 1) * iso_ / 100;
    film_ = {{"resolution", {xres_, yres_}}, {"filter", filter_}, {"color_space", "srgb"}};
    if (half_) film_["pixel_type"] = "half";
    if (film_type_ == "spectral") {
      film_["type"] = "spectral";
      if (lmin_ == 360 && lmax_ == 830) film_["buckets"] = buckets_;
      else {
        json e = json::array();
        for (int i = 0; i <= buckets_; ++i) e.push_back(lmin_ + (lmax_ - lmin_) * i / buckets_);
        film_["wavelengths"] = e;
      }
    }
    sampler_ = {{"type", "sobol"}, {"spp", spp_}, {"seed", seed_}};
    integrator_ = {{"type", "path"}, {"max_depth", max_depth_}};
    auto wfc = camera_from_world_.inverse();
    if (!wfc || !wfc->affine()) fail_at(camera_loc_, "the camera transform is not invertible or not affine");
    camera_ = {{"transform", json::array({{{"matrix", matrix_json(*wfc)}}})}, {"fov", fov_}, {"exposure", exposure_}};
    if (lens_radius_ > 0) {
      camera_["type"] = "thin_lens";
      camera_["aperture_radius"] = lens_radius_;
      camera_["focus_distance"] = focal_distance_;
      camera_["bokeh"] = {{"type", "disc"}};
    } else {
      camera_["type"] = "pinhole";
    }
  }

  void area_light(const Directive& d) {
    need_world(d, true);
    Args a(d, inherited("light"), rows_, "AreaLightSource \"" + d.strs[0] + "\"");
    if (d.strs[0] != "diffuse") {
      a.directive_status(Status::Ignored, "only diffuse area lights");
      a.finish();
      return;
    }
    double scale = a.get_float("scale", 1) * imaging_ratio_;
    json L = spectrum_param(a, "L", SpectrumUse::Illuminant, json{{"d65", scale}}, tex_, o_, scale);
    gs().area = {{"radiance", L}, {"two_sided", a.get_bool("twosided", false)}};
    if (a.has("filename")) a.note("filename", Status::Ignored, "image area lights are not supported");
    if (a.has("power")) a.note("power", Status::Ignored, "power normalisation is not supported");
    a.finish();
  }

  void light(const Directive& d) {
    need_world(d, true);
    Args a(d, inherited("light"), rows_, "LightSource \"" + d.strs[0] + "\"");
    if (d.strs[0] != "infinite") {
      a.directive_status(Status::Ignored, "only infinite lights (point, spot, distant, ... are outside the subset)");
      a.finish();
      return;
    }
    double scale = a.get_float("scale", 1) * imaging_ratio_;
    std::string file = a.get_string("filename", "");
    if (a.has("illuminance")) a.note("illuminance", Status::Ignored, "illuminance normalisation is not supported");
    if (a.has("portal")) a.note("portal", Status::Ignored, "portals are not supported");
    if (!file.empty()) {
      if (a.has("L")) a.fail("L", "give either L or filename");
      lights_.push_back({{"type", "environment_map"}, {"file", output_path(d.folder, file, o_)}, {"scale", scale}});
      a.directive_status(Status::Approximated,
                         "pbrt-v4 maps the image by its equal-area octahedral parameterisation; Sweep's environment_map "
                         "is equirectangular (+y up), and the light's transform is dropped: resample the image");
    } else {
      json L = spectrum_param(a, "L", SpectrumUse::Illuminant, json{{"d65", scale}}, tex_, o_, scale);
      lights_.push_back({{"type", "environment"}, {"radiance", L}});
    }
    a.finish();
  }

  void shape(const Directive& d) {
    need_world(d, true);
    Args a(d, inherited("shape"), rows_, "Shape \"" + d.strs[0] + "\"");
    ShapeContext c{gs().reverse, tex_, o_};
    std::vector<json> shapes = translate_shape(a, d.strs[0], c);
    if (shapes.empty()) {
      a.finish();
      return;
    }
    json mat = gs().material_name.empty() ? gs().material : json(gs().material_name);
    // pbrt's "alpha" cuts the shape out: Sweep's thin_sheet around the material.
    if (a.has("alpha")) {
      const Param* p = a.find("alpha");
      json alpha;
      if (p->type == "texture") {
        auto it = tex_.scalar.find(p->strs.at(0));
        if (it == tex_.scalar.end()) a.fail("alpha", "no float texture named \"" + p->strs[0] + "\"");
        alpha = it->second;
      } else {
        alpha = p->nums.at(0);
      }
      if (!(alpha.is_number() && alpha.get<double>() >= 1)) {
        json inner = mat.is_string() ? materials_.value(mat.get<std::string>(), json()) : mat;
        if (inner.is_null()) {
          a.note("alpha", Status::Ignored, "a cut-out of a material named before its definition");
        } else {
          mat = {{"type", "thin_sheet"}, {"alpha", alpha}, {"material", inner}};
        }
      }
    }
    for (json& s : shapes) {
      ShapeRecord r{s, {gs().ctm[0], gs().ctm[1]}, mat, json(), d.strs[0], d.loc};
      if (!gs().area.is_null()) {
        if (object_) a.directive_status(Status::Approximated, "its area light dropped: pbrt-v4 ignores area lights in object instances");
        else r.emission = gs().area;
      }
      if (object_) instances_[*object_].push_back(r);
      else emit(r, nullptr);
    }
    a.finish();
  }

  void emit(const ShapeRecord& r, const Mat4* inst) {
    Mat4 m[2] = {r.M[0], r.M[1]};
    if (inst) {
      m[0] = inst[0] * m[0];
      m[1] = inst[1] * m[1];
    }
    for (const Mat4& x : m)
      if (!x.affine()) fail_at(r.loc, "a projective transform on a shape");
    json o = {{"name", r.type + "_" + std::to_string(objects_.size())}, {"shape", r.shape}, {"material", r.material}};
    if (!r.emission.is_null()) o["emission"] = r.emission;
    if (m[0] == m[1]) {
      if (m[0] != Mat4::identity()) o["transform"] = json::array({{{"matrix", matrix_json(m[0])}}});
    } else {
      // Two-key motion: pbrt's AnimatedTransform interpolates translation, rotation (slerp) and
      // stretch separately, as Sweep's keyframes do; times relative to the exposure centre.
      o["motion"] = {{"keyframes", json::array({{{"time", t0_ - centre_}, {"transform", json::array({{{"matrix", matrix_json(m[0])}}})}},
                                                {{"time", t1_ - centre_}, {"transform", json::array({{{"matrix", matrix_json(m[1])}}})}}})}};
    }
    if (objects_.size() >= kMaxObjects) fail_at(r.loc, "more than " + std::to_string(kMaxObjects) + " shapes");
    objects_.push_back(std::move(o));
  }

  static constexpr size_t kMaxObjects = 1000000;

  const ImportOptions& o_;
  std::vector<ReportRow> rows_;
  std::vector<GState> stack_;
  std::vector<char> kinds_;  // 'A' AttributeBegin, 'T' TransformBegin, 'O' ObjectBegin
  std::map<std::string, std::pair<Mat4, Mat4>> named_;
  std::map<std::string, std::vector<ShapeRecord>> instances_;
  std::optional<std::string> object_;
  Loc object_loc_, camera_loc_, film_loc_, sampler_loc_;
  std::multimap<std::string, Loc> named_refs_;
  TextureTable tex_;
  json materials_ = json::object(), lights_ = json::array(), objects_ = json::array();
  json film_, sampler_, integrator_, camera_, filter_;
  bool world_ = false, have_camera_ = false, have_filter_ = false, half_ = true;
  Mat4 camera_from_world_ = Mat4::identity();
  double fov_ = 90, lens_radius_ = 0, focal_distance_ = 1e6, shutter_open_ = 0, shutter_close_ = 1;
  double t0_ = 0, t1_ = 1, exposure_ = 1, centre_ = 0.5, iso_ = 100, imaging_ratio_ = 1, lmin_ = 360, lmax_ = 830;
  int xres_ = 1280, yres_ = 720, spp_ = 16, max_depth_ = 5, buckets_ = 16;
  long long seed_ = 0;
  std::string film_type_ = "rgb";
};

}  // namespace

ImportResult translate(const std::vector<Directive>& directives, const ImportOptions& opts) {
  Translator t(opts);
  ImportResult r = t.run(directives);
  if (opts.strict) refuse_inexact(r.report);
  return r;
}

ImportResult import_pbrt(const std::string& path, const ImportOptions& opts) {
  ImportOptions o = opts;
  if (o.file_for_messages.empty()) o.file_for_messages = path;
  return translate(parse_file(path), o);
}

bool is_pbrt_path(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".pbrt") == 0;
}

}  // namespace sweep::pbrt
