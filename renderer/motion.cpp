#include "renderer/motion.h"

#include <array>
#include <cmath>

namespace sweep {
namespace {

// A keyframe transform split as M = T · R · S (translation, rotation, stretch: the polar
// decomposition of the linear part), so that keyframes interpolate by parts as pbrt's
// AnimatedTransform does: T and S linearly, R by quaternion slerp. Lerping the matrices instead
// shrinks a turning object, to cos(θ/2) of its size halfway through a turn by θ.
struct TransformParts {
  std::array<double, 3> t;
  std::array<double, 4> q;  // unit quaternion (w, x, y, z)
  std::array<double, 9> s;  // row-major; carries the sign when M mirrors
  bool mirrored = false;
};

using Mat3 = std::array<double, 9>;

Mat3 inverse_transpose(const Mat3& a) {
  // Cofactors over the determinant.
  Mat3 c = {a[4] * a[8] - a[5] * a[7], a[5] * a[6] - a[3] * a[8], a[3] * a[7] - a[4] * a[6],
            a[2] * a[7] - a[1] * a[8], a[0] * a[8] - a[2] * a[6], a[1] * a[6] - a[0] * a[7],
            a[1] * a[5] - a[2] * a[4], a[2] * a[3] - a[0] * a[5], a[0] * a[4] - a[1] * a[3]};
  double det = a[0] * c[0] + a[1] * c[1] + a[2] * c[2];
  for (double& v : c) v /= det;
  return c;
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
  return r;
}

std::array<double, 4> quaternion_from(const Mat3& r) {
  // Shepperd's method: divide by the largest of the four candidate magnitudes.
  double tr = r[0] + r[4] + r[8];
  std::array<double, 4> q;
  if (tr > 0) {
    double k = 0.5 / std::sqrt(tr + 1);
    q = {0.25 / k, (r[7] - r[5]) * k, (r[2] - r[6]) * k, (r[3] - r[1]) * k};
  } else if (r[0] > r[4] && r[0] > r[8]) {
    double k = 2 * std::sqrt(1 + r[0] - r[4] - r[8]);
    q = {(r[7] - r[5]) / k, 0.25 * k, (r[1] + r[3]) / k, (r[2] + r[6]) / k};
  } else if (r[4] > r[8]) {
    double k = 2 * std::sqrt(1 + r[4] - r[0] - r[8]);
    q = {(r[2] - r[6]) / k, (r[1] + r[3]) / k, 0.25 * k, (r[5] + r[7]) / k};
  } else {
    double k = 2 * std::sqrt(1 + r[8] - r[0] - r[4]);
    q = {(r[3] - r[1]) / k, (r[2] + r[6]) / k, (r[5] + r[7]) / k, 0.25 * k};
  }
  double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& v : q) v /= n;
  return q;
}

Mat3 rotation_from(const std::array<double, 4>& q) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

TransformParts decompose(const Affine& m) {
  TransformParts p;
  p.t = {m.m[3], m.m[7], m.m[11]};
  Mat3 a = {m.m[0], m.m[1], m.m[2], m.m[4], m.m[5], m.m[6], m.m[8], m.m[9], m.m[10]};
  // A mirror has no rotation quaternion: decompose −A (a proper transform in 3D) and give S the sign.
  p.mirrored = m.determinant3() < 0;
  if (p.mirrored)
    for (double& v : a) v = -v;
  // Polar decomposition by the averaging iteration R ← (R + R^-T) / 2, which converges
  // quadratically to the rotation factor of a non-singular matrix.
  Mat3 r = a;
  for (int it = 0; it < 100; ++it) {
    Mat3 inv_t = inverse_transpose(r), next;
    double change = 0;
    for (int i = 0; i < 9; ++i) {
      next[i] = 0.5 * (r[i] + inv_t[i]);
      change = std::max(change, std::abs(next[i] - r[i]));
    }
    r = next;
    if (change < 1e-14) break;
  }
  p.q = quaternion_from(r);
  Mat3 rt = {r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]};
  p.s = multiply(rt, a);  // S = Rᵀ A
  if (p.mirrored)
    for (double& v : p.s) v = -v;
  return p;
}

// Angle in degrees of the rotation between two keyframes (the shorter way round).
double turn_degrees(const TransformParts& a, const TransformParts& b) {
  double d = std::abs(a.q[0] * b.q[0] + a.q[1] * b.q[1] + a.q[2] * b.q[2] + a.q[3] * b.q[3]);
  return 2 * std::acos(std::min(1.0, d)) * 180 / kPiD;
}

Affine interpolate(double f, const Affine& ma, const Affine& mb, const TransformParts& a, const TransformParts& b) {
  // Through a change of handedness there is no continuous path: fall back to the matrices.
  if (a.mirrored != b.mirrored) return Affine::lerp(float(f), ma, mb);
  std::array<double, 4> qb = b.q;
  double d = a.q[0] * qb[0] + a.q[1] * qb[1] + a.q[2] * qb[2] + a.q[3] * qb[3];
  if (d < 0) {  // q and −q are the same rotation: take the shorter arc
    for (double& v : qb) v = -v;
    d = -d;
  }
  std::array<double, 4> q;
  if (d > 0.9999995) {  // nearly equal: normalised lerp avoids dividing by sin θ ≈ 0
    for (int i = 0; i < 4; ++i) q[i] = (1 - f) * a.q[i] + f * qb[i];
  } else {
    double th = std::acos(d), wa = std::sin((1 - f) * th) / std::sin(th), wb = std::sin(f * th) / std::sin(th);
    for (int i = 0; i < 4; ++i) q[i] = wa * a.q[i] + wb * qb[i];
  }
  double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& v : q) v /= n;
  Mat3 s;
  for (int i = 0; i < 9; ++i) s[i] = (1 - f) * a.s[i] + f * b.s[i];
  Mat3 lin = multiply(rotation_from(q), s);
  Affine r;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) r.m[row * 4 + col] = float(lin[row * 3 + col]);
    r.m[row * 4 + 3] = float((1 - f) * a.t[row] + f * b.t[row]);
  }
  return r;
}

}  // namespace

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
      if (!fits_float(x.get<double>())) fail(i, "numbers must be finite and fit a float (magnitude 1.2e-38 to 3.4e38, or 0)");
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
    // Each step's numbers fit a float, but their product need not (ten translates of 1e38): an
    // infinite entry would place the object nowhere and the render would silently lose it.
    for (float e : xf.m)
      if (!std::isfinite(e)) fail(i, "the transform composed up to this step overflows a float");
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
    // Resample to Embree's equally spaced time steps: at least 4 per keyframe interval, and dense
    // enough that no step turns by more than 2° (Embree lerps the matrices between steps, which
    // shrinks a turning object by at most 1 − cos 1° = 1.5e-4), within Embree's 129 steps.
    std::vector<TransformParts> parts;
    for (auto& x : xfs) parts.push_back(decompose(x));
    double needed = 4.0 * double(times.size() - 1);
    for (size_t j = 0; j + 1 < times.size(); ++j)
      needed = std::max(needed, std::ceil(turn_degrees(parts[j], parts[j + 1]) / 2 * T / (times[j + 1] - times[j])));
    int n = int(std::clamp(needed, 1.0, 128.0)) + 1;
    std::vector<Affine> steps;
    for (int i = 0; i < n; ++i) {
      float t = -T / 2 + T * float(i) / float(n - 1);
      size_t j = std::upper_bound(times.begin(), times.end(), t) - times.begin();
      if (j == 0) steps.push_back(xfs.front());
      else if (j == times.size()) steps.push_back(xfs.back());
      else steps.push_back(interpolate((t - times[j - 1]) / (times[j] - times[j - 1]), xfs[j - 1], xfs[j], parts[j - 1], parts[j]));
    }
    out = Motion(steps);
  } else {
    m.fail("expected \"velocity\" or \"keyframes\"");
  }
  m.check_unused();
  // A velocity or keyframe that fits a float can still carry the object beyond one over the
  // exposure (the transform times the motion).
  for (const Affine& step : out.steps())
    for (float e : step.m)
      if (!std::isfinite(e)) m.fail(m.has("velocity") ? "velocity" : "keyframes", "the motion carries the object beyond float range");
  return out;
}

}  // namespace sweep
