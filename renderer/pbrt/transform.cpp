#include "renderer/pbrt/transform.h"

#include <cmath>

namespace sweep::pbrt {

Mat4 Mat4::identity() {
  Mat4 r;
  for (int i = 0; i < 4; ++i) r.m[i][i] = 1;
  return r;
}

Mat4 Mat4::translate(double x, double y, double z) {
  Mat4 r = identity();
  r.m[0][3] = x;
  r.m[1][3] = y;
  r.m[2][3] = z;
  return r;
}

Mat4 Mat4::scale(double x, double y, double z) {
  Mat4 r = identity();
  r.m[0][0] = x;
  r.m[1][1] = y;
  r.m[2][2] = z;
  return r;
}

Mat4 Mat4::rotate(double degrees, double x, double y, double z) {
  double len = std::sqrt(x * x + y * y + z * z);
  Mat4 r = identity();
  if (len == 0) return r;
  x /= len, y /= len, z /= len;
  double t = degrees * M_PI / 180, s = std::sin(t), c = std::cos(t);
  r.m[0][0] = x * x + (1 - x * x) * c;
  r.m[0][1] = x * y * (1 - c) - z * s;
  r.m[0][2] = x * z * (1 - c) + y * s;
  r.m[1][0] = x * y * (1 - c) + z * s;
  r.m[1][1] = y * y + (1 - y * y) * c;
  r.m[1][2] = y * z * (1 - c) - x * s;
  r.m[2][0] = x * z * (1 - c) - y * s;
  r.m[2][1] = y * z * (1 - c) + x * s;
  r.m[2][2] = z * z + (1 - z * z) * c;
  return r;
}

std::optional<Mat4> Mat4::look_at(const double* v) {
  double dir[3] = {v[3] - v[0], v[4] - v[1], v[5] - v[2]};
  double up[3] = {v[6], v[7], v[8]};
  auto norm = [](double* a) {
    double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (l == 0 || !std::isfinite(l)) return false;
    for (int i = 0; i < 3; ++i) a[i] /= l;
    return true;
  };
  auto cross = [](const double* a, const double* b, double* o) {
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
  };
  if (!norm(dir) || !norm(up)) return std::nullopt;
  double right[3], new_up[3];
  cross(up, dir, right);
  if (!norm(right)) return std::nullopt;
  cross(dir, right, new_up);
  Mat4 world_from_camera = identity();
  for (int i = 0; i < 3; ++i) {
    world_from_camera.m[i][0] = right[i];
    world_from_camera.m[i][1] = new_up[i];
    world_from_camera.m[i][2] = dir[i];
    world_from_camera.m[i][3] = v[i];
  }
  return world_from_camera.inverse();
}

Mat4 Mat4::from_pbrt(const double* v) {
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r.m[i][j] = v[j * 4 + i];
  return r;
}

Mat4 Mat4::operator*(const Mat4& o) const {
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += m[i][k] * o.m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

double Mat4::det3() const {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

std::optional<Mat4> Mat4::inverse() const {
  // Gauss-Jordan with partial pivoting.
  double a[4][8];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 8; ++j) a[i][j] = j < 4 ? m[i][j] : (j - 4 == i ? 1 : 0);
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
    if (std::fabs(a[p][c]) < 1e-300 || !std::isfinite(a[p][c])) return std::nullopt;
    if (p != c)
      for (int j = 0; j < 8; ++j) std::swap(a[p][j], a[c][j]);
    double d = a[c][c];
    for (int j = 0; j < 8; ++j) a[c][j] /= d;
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      double f = a[r][c];
      if (f != 0)
        for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
    }
  }
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r.m[i][j] = a[i][j + 4];
  return r;
}

}  // namespace sweep::pbrt
