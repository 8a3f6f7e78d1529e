#include "camera/bokeh_transform.h"

#include <cmath>

#include <tbb/parallel_for.h>

namespace sweep {

// Bessel functions by glibc's j0/j1 (POSIX libm: rational approximations, the asymptotic form for
// large arguments, a few ulp), not std::cyl_bessel_j: libstdc++'s series and recurrences take
// O(z) steps, which made `sweep mtf --bokeh disc --A 2000` spend 98 % of its 17 s in them.
double jinc(double z) {
  if (std::abs(z) < 1e-6) return 1 - z * z / 8;
  return 2 * ::j1(std::abs(z)) / std::abs(z);
}

double sinc(double z) { return std::abs(z) < 1e-6 ? 1 - z * z / 6 : std::sin(z) / z; }

namespace {

// 8-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGLx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                            0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double kGLw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                            0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

}  // namespace

BokehTransform::BokehTransform(const Bokeh& b, double angle_rad, double q_max) {
  if (b.name() == "disc") {
    kind_ = Kind::Disc;
    method_ = "closed form jinc";
  } else if (b.name() == "bowl") {
    kind_ = Kind::Bowl;
    method_ = "closed form sinc";
  } else if (b.radially_symmetric()) {
    kind_ = Kind::Table;
    method_ = "Hankel transform of the radial CDF (tabulated)";
    build_hankel(b, q_max);
  } else {
    kind_ = Kind::Table;
    method_ = "Fourier slice of the density projection (tabulated)";
    build_slice(b, angle_rad, q_max);
  }
}

void BokehTransform::build_hankel(const Bokeh& b, double q_max) {
  // Nodes in u = F(r): 128 panels of 8 Gauss-Legendre points; r(u) by bisection on F.
  const int panels = 128;
  std::vector<double> r, wt;
  for (int p = 0; p < panels; ++p)
    for (int k = 0; k < 8; ++k) {
      double u = (p + 0.5 + 0.5 * kGLx[k]) / panels, lo = 0, hi = 1;
      for (int it = 0; it < 60; ++it) {
        double mid = 0.5 * (lo + hi);
        (b.radial_cdf(mid) < u ? lo : hi) = mid;
      }
      r.push_back(0.5 * (lo + hi));
      wt.push_back(0.5 * kGLw[k] / panels);
    }
  size_t n = size_t(std::ceil(q_max / dq_)) + 3;
  table_.assign(n, 0.0);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    double q = double(i) * dq_, s = 0;
    for (size_t k = 0; k < r.size(); ++k) s += wt[k] * ::j0(2 * kPiD * q * r[k]);
    table_[i] = s;
  });
}

void BokehTransform::build_slice(const Bokeh& b, double angle, double q_max) {
  const int grid = 1024, bins = 4096;
  double ex = std::cos(angle), ey = std::sin(angle), cell = 2.0 / grid;
  std::vector<double> proj(bins, 0.0);
  // Rows are independent; each writes its own partial projection, summed in row order.
  std::vector<std::vector<double>> partial(grid);
  tbb::parallel_for(0, grid, [&](int j) {
    partial[j].assign(bins, 0.0);
    double y = -1 + (j + 0.5) * cell;
    for (int i = 0; i < grid; ++i) {
      double x = -1 + (i + 0.5) * cell;
      double d = b.density({float(x), float(y)});
      if (d <= 0) continue;
      double xi = ex * x + ey * y;  // in [-√2, √2] but the density is 0 beyond the unit disc
      int k = std::clamp(int((xi + 1) * 0.5 * bins), 0, bins - 1);
      partial[j][k] += d * cell * cell;
    }
  });
  for (int j = 0; j < grid; ++j)
    for (int k = 0; k < bins; ++k) proj[k] += partial[j][k];
  size_t n = size_t(std::ceil(q_max / dq_)) + 3;
  table_.assign(n, 0.0);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    double q = double(i) * dq_;
    double xi0 = -1 + 1.0 / bins, dxi = 2.0 / bins;
    std::complex<double> rot = std::polar(1.0, -2 * kPiD * q * dxi), e = std::polar(1.0, -2 * kPiD * q * xi0), s = 0;
    for (int k = 0; k < bins; ++k) {
      s += proj[k] * e;
      e *= rot;
      if ((k & 255) == 255) e = std::polar(1.0, -2 * kPiD * q * (xi0 + (k + 1) * dxi));  // stop drift
    }
    table_[i] = s;
  });
}

std::complex<double> BokehTransform::operator()(double q) const {
  switch (kind_) {
    case Kind::Disc: return jinc(2 * kPiD * q);
    case Kind::Bowl: return sinc(2 * kPiD * q);
    case Kind::Table: break;
  }
  bool neg = q < 0;
  double x = std::abs(q) / dq_;
  size_t i = size_t(x);
  if (i + 2 >= table_.size()) throw std::out_of_range("BokehTransform: frequency beyond the table");
  double t = x - double(i);
  auto at = [&](long k) { return k < 0 ? std::conj(table_[size_t(-k)]) : table_[size_t(k)]; };
  std::complex<double> p0 = at(long(i) - 1), p1 = at(long(i)), p2 = at(long(i) + 1), p3 = at(long(i) + 2);
  // Catmull-Rom
  std::complex<double> v = p1 + 0.5 * t * (p2 - p0 + t * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + t * (3.0 * (p1 - p2) + p3 - p0)));
  return neg ? std::conj(v) : v;
}

}  // namespace sweep
