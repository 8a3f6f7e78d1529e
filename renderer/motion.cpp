#include "renderer/motion.h"

namespace sweep {

Affine Motion::at(float t) const {
  if (steps_.size() == 1) return steps_[0];
  float f = std::clamp(t, 0.f, 1.f) * float(steps_.size() - 1);
  size_t i = std::min(size_t(f), steps_.size() - 2);
  return Affine::lerp(f - float(i), steps_[i], steps_[i + 1]);
}

Vec3 Motion::velocity(Vec3 p, float exposure) const {
  if (is_static() || exposure <= 0) return {0, 0, 0};
  // Central difference over half a time step either side of the exposure centre, in double: exact
  // for linear motion (two steps: the whole exposure), and free of the cancellation a tiny step
  // would suffer in float.
  const double h = 0.5 / double(steps_.size() - 1);
  auto point_at = [&](double t) {
    double f = t * double(steps_.size() - 1);
    size_t i = std::min(size_t(f), steps_.size() - 2);
    double a = f - double(i);
    const auto &m0 = steps_[i].m, &m1 = steps_[i + 1].m;
    std::array<double, 3> r{};
    for (int row = 0; row < 3; ++row) {
      double v0 = m0[row * 4] * p.x + m0[row * 4 + 1] * p.y + m0[row * 4 + 2] * p.z + m0[row * 4 + 3];
      double v1 = m1[row * 4] * p.x + m1[row * 4 + 1] * p.y + m1[row * 4 + 2] * p.z + m1[row * 4 + 3];
      r[row] = (1 - a) * v0 + a * v1;
    }
    return r;
  };
  auto a = point_at(0.5 - h), b = point_at(0.5 + h);
  double dt = 2 * h * exposure;
  return {float((b[0] - a[0]) / dt), float((b[1] - a[1]) / dt), float((b[2] - a[2]) / dt)};
}

Affine parse_transform(const json& list, Params& owner, const std::string& key) {
  std::string where = owner.path_of(key);
  auto fail = [&](size_t i, const std::string& msg) {
    throw InputError(located(owner.file(), where + "[" + std::to_string(i) + "]", msg));
  };
  if (!list.is_array()) throw InputError(located(owner.file(), where, "expected an array of transform steps"));
  Affine xf;
  for (size_t i = 0; i < list.size(); ++i) {
    const json& step = list[i];
    if (!step.is_object() || step.size() != 1) fail(i, "each step is one of {\"translate\"|\"scale\"|\"rotate\"|\"matrix\": ...}");
    auto it = step.begin();
    std::vector<double> v;
    if (!it.value().is_array()) fail(i, "expected an array of numbers");
    for (auto& x : it.value()) {
      if (!x.is_number()) fail(i, "expected an array of numbers");
      v.push_back(x.get<double>());
    }
    Affine s;
    if (it.key() == "translate") {
      if (v.size() != 3) fail(i, "translate takes [x, y, z]");
      s = Affine::translate({float(v[0]), float(v[1]), float(v[2])});
    } else if (it.key() == "scale") {
      if (v.size() == 1) v = {v[0], v[0], v[0]};
      if (v.size() != 3) fail(i, "scale takes [s] or [sx, sy, sz]");
      if (v[0] == 0 || v[1] == 0 || v[2] == 0) fail(i, "scale must be non-zero");
      s = Affine::scale({float(v[0]), float(v[1]), float(v[2])});
    } else if (it.key() == "rotate") {
      if (v.size() != 4) fail(i, "rotate takes [degrees, ax, ay, az]");
      if (v[1] == 0 && v[2] == 0 && v[3] == 0) fail(i, "rotation axis must be non-zero");
      s = Affine::rotate(float(v[0]), {float(v[1]), float(v[2]), float(v[3])});
    } else if (it.key() == "matrix") {
      if (v.size() != 12 && v.size() != 16) fail(i, "matrix takes 12 or 16 numbers, row-major");
      for (int k = 0; k < 12; ++k) s.m[k] = float(v[k]);
      if (s.determinant3() == 0) fail(i, "matrix is singular");
    } else {
      fail(i, "unknown transform \"" + it.key() + "\": expected translate, scale, rotate or matrix");
    }
    xf = s * xf;  // later steps apply after earlier ones
  }
  return xf;
}

Motion parse_motion(Params& o, float T) {
  Affine base = o.has("transform") ? parse_transform(o.get_json("transform"), o, "transform") : Affine{};
  if (!o.has("motion")) return Motion(base);
  Params m = o.child("motion");
  Motion out;
  if (m.has("velocity")) {
    Vec3 v = m.get_vec3("velocity");
    // Positions at shutter open and close: the object is at `base` at the exposure centre.
    out = Motion({Affine::translate(v * (-T / 2)) * base, Affine::translate(v * (T / 2)) * base});
  } else if (m.has("keyframes")) {
    auto keys = m.children("keyframes");
    if (keys.empty()) m.fail("keyframes", "needs at least one keyframe");
    std::vector<float> times;
    std::vector<Affine> xfs;
    for (auto& k : keys) {
      float t = k.get_float("time");
      if (!times.empty() && t <= times.back()) k.fail("time", "keyframe times must increase");
      times.push_back(t);
      xfs.push_back(parse_transform(k.get_json("transform"), k, "transform") * base);
      k.check_unused();
    }
    // Resample to 4 steps per keyframe interval (at least 2), piecewise linear, held at the ends.
    int n = std::max(2, 4 * int(times.size() - 1) + 1);
    std::vector<Affine> steps;
    for (int i = 0; i < n; ++i) {
      float t = -T / 2 + T * float(i) / float(n - 1);
      size_t j = std::upper_bound(times.begin(), times.end(), t) - times.begin();
      if (j == 0) steps.push_back(xfs.front());
      else if (j == times.size()) steps.push_back(xfs.back());
      else steps.push_back(Affine::lerp((t - times[j - 1]) / (times[j] - times[j - 1]), xfs[j - 1], xfs[j]));
    }
    out = Motion(steps);
  } else {
    m.fail("expected \"velocity\" or \"keyframes\"");
  }
  m.check_unused();
  return out;
}

}  // namespace sweep
