// The quadrant area integrates the clipped chord length ∫ (clamp(Y, −h, h) + h) dx with
// h(x) = √(1 − x²) in closed form: the primitive of h is (x·h + asin x)/2, and clamp(Y, −h, h)
// equals Y where |x| <= √(1 − Y²) and ±h outside that range.
#include "camera/disc_area.h"

#include <algorithm>
#include <cmath>

namespace sweep {
namespace {

double half_chord_primitive(double x) {  // ∫_0^x √(1 − t²) dt
  x = std::clamp(x, -1.0, 1.0);
  return 0.5 * (x * std::sqrt(std::max(0.0, 1 - x * x)) + std::asin(x));
}

}  // namespace

double unit_disc_quadrant_area(double X, double Y) {
  if (X <= -1 || Y <= -1) return 0;
  X = std::min(X, 1.0);
  Y = std::min(Y, 1.0);
  double lower = half_chord_primitive(X) - half_chord_primitive(-1);  // ∫ h: the part below y = 0
  double a = std::sqrt(std::max(0.0, 1 - Y * Y));
  double sign = Y >= 0 ? 1 : -1;
  // ∫_{-1}^{X} clamp(Y, −h, h) dx over the three ranges [−1, −a], [−a, a], [a, 1].
  double outer_left = sign * (half_chord_primitive(std::min(X, -a)) - half_chord_primitive(-1));
  double middle = Y * (std::clamp(X, -a, a) + a);
  double outer_right = X > a ? sign * (half_chord_primitive(X) - half_chord_primitive(a)) : 0.0;
  return std::max(0.0, lower + outer_left + middle + outer_right);
}

double disc_rect_area(double radius, double x0, double x1, double y0, double y1) {
  if (radius <= 0 || x1 <= x0 || y1 <= y0) return 0;
  double s = 1 / radius;
  x0 *= s; x1 *= s; y0 *= s; y1 *= s;
  if (x0 >= 1 || y0 >= 1 || x1 <= -1 || y1 <= -1) return 0;
  double a = unit_disc_quadrant_area(x1, y1) - unit_disc_quadrant_area(x0, y1) -
             unit_disc_quadrant_area(x1, y0) + unit_disc_quadrant_area(x0, y0);
  return std::clamp(a, 0.0, (x1 - x0) * (y1 - y0)) * radius * radius;
}

}  // namespace sweep
