#include "renderer/math.h"

namespace sweep {

Affine Affine::rotate(float degrees, Vec3 axis) {
  Vec3 a = normalize(axis);
  float th = degrees * kPi / 180.f, c = std::cos(th), s = std::sin(th), C = 1 - c;
  Affine r;
  r.m = {a.x * a.x * C + c,       a.x * a.y * C - a.z * s, a.x * a.z * C + a.y * s, 0,
         a.y * a.x * C + a.z * s, a.y * a.y * C + c,       a.y * a.z * C - a.x * s, 0,
         a.z * a.x * C - a.y * s, a.z * a.y * C + a.x * s, a.z * a.z * C + c,       0};
  return r;
}

Vec3 Affine::normal(Vec3 n) const {
  // Rows of the cofactor matrix of the linear part.
  Vec3 c0 = cross(Vec3{m[4], m[5], m[6]}, Vec3{m[8], m[9], m[10]});
  Vec3 c1 = cross(Vec3{m[8], m[9], m[10]}, Vec3{m[0], m[1], m[2]});
  Vec3 c2 = cross(Vec3{m[0], m[1], m[2]}, Vec3{m[4], m[5], m[6]});
  Vec3 r = c0 * n.x + c1 * n.y + c2 * n.z;
  return determinant3() < 0 ? -r : r;
}

Affine Affine::inverse() const {
  float det = determinant3();
  float id = 1.f / det;
  Affine r;
  r.m[0] = (m[5] * m[10] - m[6] * m[9]) * id;
  r.m[1] = (m[2] * m[9] - m[1] * m[10]) * id;
  r.m[2] = (m[1] * m[6] - m[2] * m[5]) * id;
  r.m[4] = (m[6] * m[8] - m[4] * m[10]) * id;
  r.m[5] = (m[0] * m[10] - m[2] * m[8]) * id;
  r.m[6] = (m[2] * m[4] - m[0] * m[6]) * id;
  r.m[8] = (m[4] * m[9] - m[5] * m[8]) * id;
  r.m[9] = (m[1] * m[8] - m[0] * m[9]) * id;
  r.m[10] = (m[0] * m[5] - m[1] * m[4]) * id;
  Vec3 t{m[3], m[7], m[11]};
  Vec3 it = r.vector(t);
  r.m[3] = -it.x; r.m[7] = -it.y; r.m[11] = -it.z;
  return r;
}

Affine Affine::operator*(const Affine& b) const {
  Affine r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      float v = m[i * 4 + 0] * b.m[0 * 4 + j] + m[i * 4 + 1] * b.m[1 * 4 + j] + m[i * 4 + 2] * b.m[2 * 4 + j];
      if (j == 3) v += m[i * 4 + 3];
      r.m[i * 4 + j] = v;
    }
  }
  return r;
}

}  // namespace sweep
