// 4×4 matrices in double precision, as pbrt-v4 composes them (src/pbrt/util/transform.cpp): every
// directive post-multiplies the current transform (CTM = CTM · T), so inside the world block the
// CTM maps object space to world space, and at Camera it maps world space to camera space.
#pragma once
#include <array>
#include <optional>

namespace sweep::pbrt {

struct Mat4 {
  std::array<std::array<double, 4>, 4> m{};
  static Mat4 identity();
  static Mat4 translate(double x, double y, double z);
  static Mat4 scale(double x, double y, double z);
  static Mat4 rotate(double degrees, double ax, double ay, double az);  // Rodrigues, axis normalised
  // pbrt's LookAt: camera-from-world of an eye looking at `look` with `up`, +x = up × dir (pbrt's
  // left-handed camera space); nullopt when up is parallel to the view direction or eye == look.
  static std::optional<Mat4> look_at(const double* v9);
  // Transform/ConcatTransform: pbrt reads the 16 numbers column by column (translation in 12-14).
  static Mat4 from_pbrt(const double* v16);
  Mat4 operator*(const Mat4& o) const;
  bool operator==(const Mat4& o) const { return m == o.m; }
  bool operator!=(const Mat4& o) const { return !(m == o.m); }
  std::optional<Mat4> inverse() const;
  double det3() const;  // of the linear part: < 0 swaps handedness
  bool affine() const { return m[3][0] == 0 && m[3][1] == 0 && m[3][2] == 0 && m[3][3] == 1; }
};

}  // namespace sweep::pbrt
