#include "renderer/sprague.h"

#include <stdexcept>

namespace sweep {

std::vector<double> sprague_interpolate(const std::vector<double>& y, int k) {
  const size_t n = y.size();
  if (n < 6) throw std::invalid_argument("sprague_interpolate: needs at least 6 nodes");
  if (k < 1) throw std::invalid_argument("sprague_interpolate: the refinement must be at least 1");
  // The two extra nodes at each end (CIE 167:2005, Table 4 / Westland & Ripamonti), each from the
  // six nodes nearest that end, divided by 209.
  static const double kEnd[4][6] = {{884, -1960, 3033, -2648, 1080, -180},
                                    {508, -540, 488, -367, 144, -24},
                                    {-24, 144, -367, 488, -540, 508},
                                    {-180, 1080, -2648, 3033, -1960, 884}};
  std::vector<double> p(n + 4);
  for (size_t i = 0; i < n; ++i) p[i + 2] = y[i];
  for (int r = 0; r < 2; ++r) {
    double lo = 0, hi = 0;
    for (int j = 0; j < 6; ++j) {
      lo += kEnd[r][j] * y[j];
      hi += kEnd[r + 2][j] * y[n - 6 + j];
    }
    p[r] = lo / 209;
    p[n + 2 + r] = hi / 209;
  }
  // On [x_i, x_{i+1}] with X = (x − x_i) / h ∈ [0, 1]: f = Σ a_m X^m, the a_m from the six nodes
  // x_{i−2} .. x_{i+3} (Sprague's coefficients, over 24).
  static const double kA[5][6] = {{2, -16, 0, 16, -2, 0},
                                  {-1, 16, -30, 16, -1, 0},
                                  {-9, 39, -70, 66, -33, 7},
                                  {13, -64, 126, -124, 61, -12},
                                  {-5, 25, -50, 50, -25, 5}};
  std::vector<double> out((n - 1) * size_t(k) + 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double* q = &p[i];  // q[2] is node i
    double a[6] = {q[2]};
    for (int m = 0; m < 5; ++m) {
      double s = 0;
      for (int j = 0; j < 6; ++j) s += kA[m][j] * q[j];
      a[m + 1] = s / 24;
    }
    out[i * k] = y[i];  // the node itself, exactly
    for (int s = 1; s < k; ++s) {
      double X = double(s) / k;
      out[i * k + s] = a[0] + X * (a[1] + X * (a[2] + X * (a[3] + X * (a[4] + X * a[5]))));
    }
  }
  out.back() = y.back();
  return out;
}

}  // namespace sweep
