#include "renderer/rgb2spec_refine.h"

#include <immintrin.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <stdexcept>

#include "renderer/rgb2spec_fit.h"
#include "renderer/spectrum.h"

namespace sweep {
namespace {

// Nodes t = (λ − 360) / 470 and weights w·D65(λ)·M·(x̄, ȳ, z̄)(λ) / ∫ȳ of the film's integral, so
// that film_srgb = Σ S(x(t)) · w_rgb. Two Gauss-Legendre points per 1 nm interval: exact for the
// piecewise-quadratic D65 × CMF product times any cubic; inside the gamut the fitted coefficients
// stay below ~270 (measured over a 64³ grid), whose steepest transitions span a few nm, where the
// rule is good to ~1e-7 (the test "film quadrature" checks it against 36 points per nm).
struct Quadrature {
  // Four nodes a block, so that the sum runs as AVX2 vectors of four doubles; the node count
  // (940) is a multiple of four. Structure of arrays within a block.
  struct Block {
    alignas(32) double t[4], w[3][4];
  };
  std::vector<Block> blocks;
};

template <class F>
void for_each_node(int intervals_per_nm, int points, F&& f) {
  static const double x2[2] = {-0.5773502691896257, 0.5773502691896257}, w2[2] = {1, 1};
  static const double x3[3] = {-0.7745966692414834, 0, 0.7745966692414834},
                      w3[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  const double* x = points == 2 ? x2 : x3;
  const double* w = points == 2 ? w2 : w3;
  const int n = int(kLambdaMax - kLambdaMin) * intervals_per_nm;
  const double h = 1.0 / intervals_per_nm;
  for (int i = 0; i < n; ++i) {
    double mid = kLambdaMin + (i + 0.5) * h;
    for (int k = 0; k < points; ++k) f(mid + 0.5 * h * x[k], 0.5 * h * w[k]);
  }
}

// The film's weight at λ: D65 (as make_d65(1) evaluates it) times the CMFs (as to_xyz does), in sRGB.
std::array<double, 3> srgb_weight(const Spectrum& d65, double lambda) {
  float l = float(lambda);
  double e = d65.value(l) / cie_y_integral();
  double X = e * cie_x(l), Y = e * cie_y(l), Z = e * cie_z(l);
  std::array<double, 3> r;
  for (int i = 0; i < 3; ++i) r[i] = kXyzToSrgb[i][0] * X + kXyzToSrgb[i][1] * Y + kXyzToSrgb[i][2] * Z;
  return r;
}

const Quadrature& quadrature() {
  static const Quadrature q = [] {
    Quadrature q;
    auto d65 = make_d65(1);
    int n = 0;
    for_each_node(1, 2, [&](double lambda, double w) {
      if (n % 4 == 0) q.blocks.emplace_back();
      Quadrature::Block& b = q.blocks.back();
      auto r = srgb_weight(*d65, lambda);
      b.t[n % 4] = (lambda - kLambdaMin) / (kLambdaMax - kLambdaMin);
      for (int i = 0; i < 3; ++i) b.w[i][n % 4] = w * r[i];
      ++n;
    });
    if (n % 4 != 0) throw std::logic_error("film quadrature: node count not a multiple of 4");
    return q;
  }();
  return q;
}

// A bound on the coefficients, so that a value the sigmoid cannot reach (a channel at 0) does not
// drive them without limit. Inside the gamut the fits stay below ~270, whose transitions the 1 nm
// rule resolves; near 2000 a transition is ~0.2 nm wide and the rule is no longer exact, but only
// boundary values get there.
constexpr double kMaxCoeff = 2000;

bool solve3(double A[3][3], const double b[3], double x[3]) {
  // Cramer's rule in double: the 3 × 3 Jacobian is well scaled away from the gamut boundary, and
  // a singular one (det 0) ends the iteration.
  double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
  for (int j = 0; j < 3; ++j) {
    double M[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M[r][c] = c == j ? b[r] : A[r][c];
    x[j] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
            M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
           det;
  }
  return true;
}

}  // namespace

namespace {
double hsum(__m256d v) {
  alignas(32) double a[4];
  _mm256_store_pd(a, v);
  return (a[0] + a[1]) + (a[2] + a[3]);
}
}  // namespace

std::array<double, 3> film_srgb_of_sigmoid(const std::array<double, 3>& c, double (*J)[3]) {
  // Σ S(x(t)) w and Σ dS/dx · (t², t, 1) w, with S = 1/2 + x / (2 sqrt(1 + x²)) and
  // dS/dx = 1 / (2 (1 + x²)^{3/2}); one sqrt and one division a node.
  const Quadrature& q = quadrature();
  const __m256d c0 = _mm256_set1_pd(c[0]), c1 = _mm256_set1_pd(c[1]), c2 = _mm256_set1_pd(c[2]);
  const __m256d one = _mm256_set1_pd(1), half = _mm256_set1_pd(0.5);
  __m256d r[3], j[3][3];
  for (int k = 0; k < 3; ++k) {
    r[k] = _mm256_setzero_pd();
    for (int m = 0; m < 3; ++m) j[k][m] = _mm256_setzero_pd();
  }
  for (const Quadrature::Block& b : q.blocks) {
    __m256d t = _mm256_load_pd(b.t);
    __m256d x = _mm256_fmadd_pd(_mm256_fmadd_pd(c0, t, c1), t, c2);
    __m256d inv = _mm256_div_pd(one, _mm256_sqrt_pd(_mm256_fmadd_pd(x, x, one)));
    __m256d s = _mm256_fmadd_pd(_mm256_mul_pd(half, x), inv, half);
    __m256d w[3] = {_mm256_load_pd(b.w[0]), _mm256_load_pd(b.w[1]), _mm256_load_pd(b.w[2])};
    for (int k = 0; k < 3; ++k) r[k] = _mm256_fmadd_pd(s, w[k], r[k]);
    if (J) {
      __m256d ds = _mm256_mul_pd(_mm256_mul_pd(half, inv), _mm256_mul_pd(inv, inv));
      __m256d g[3] = {_mm256_mul_pd(_mm256_mul_pd(ds, t), t), _mm256_mul_pd(ds, t), ds};
      for (int k = 0; k < 3; ++k)
        for (int m = 0; m < 3; ++m) j[k][m] = _mm256_fmadd_pd(g[m], w[k], j[k][m]);
    }
  }
  if (J)
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < 3; ++m) J[k][m] = hsum(j[k][m]);
  return {hsum(r[0]), hsum(r[1]), hsum(r[2])};
}

std::array<double, 3> film_srgb_of_polynomial(const SigmoidPolynomial& p, int intervals_per_nm) {
  auto d65 = make_d65(1);
  double r[3] = {0, 0, 0};
  for_each_node(intervals_per_nm, 3, [&](double lambda, double w) {
    auto wt = srgb_weight(*d65, lambda);
    double s = p(float(lambda));
    for (int k = 0; k < 3; ++k) r[k] += w * s * wt[k];
  });
  return {r[0], r[1], r[2]};
}

SigmoidFit fit_sigmoid_exact(Vec3 rgb) {
  double target[3], scale[3];
  for (int k = 0; k < 3; ++k) {
    target[k] = std::clamp(rgb[k], 0.f, 1.f);
    // Relative residuals: a channel of 0.001 must come back to 1e-4 of itself too.
    scale[k] = std::max(target[k], 1e-7);
  }
  SigmoidFit fit;
  const float inf = std::numeric_limits<float>::infinity();
  if (target[0] == target[1] && target[1] == target[2] && (target[0] <= 0 || target[0] >= 1)) {
    // Black and white reflectances: the constants 0 and 1 (the sigmoid's limits).
    fit.poly = {0, 0, target[0] <= 0 ? -inf : inf};
    auto back = film_srgb_of_polynomial(fit.poly, 1);
    for (int k = 0; k < 3; ++k)
      fit.max_rel_error = std::max(fit.max_rel_error, target[k] > 0 ? std::abs(back[k] / target[k] - 1) : 0.0);
    return fit;
  }
  SigmoidPolynomial seed = rgb_to_sigmoid_table(Vec3{float(target[0]), float(target[1]), float(target[2])});
  std::array<double, 3> c = {seed.c0, seed.c1, seed.c2};
  auto residual = [&](const std::array<double, 3>& cc, double J[3][3], double F[3]) {
    auto v = film_srgb_of_sigmoid(cc, J);
    double e = 0;
    for (int k = 0; k < 3; ++k) {
      F[k] = v[k] - target[k];
      e += (F[k] / scale[k]) * (F[k] / scale[k]);
    }
    return e;
  };
  double J[3][3], F[3];
  double err = residual(c, J, F);
  // Until every channel is within ~1e-7 of its target (the float evaluation of S in the renderer
  // cannot do better); Newton from the table's start takes two or three steps. A channel at 0
  // (weighted by 1e7) can take many more: a step that overshoots it below 0 is then followed by
  // short backtracked steps until the others catch up (0.524, 0, 0.0159 takes 45), hence the cap.
  for (int it = 0; it < 100 && err > 1e-14; ++it) {
    double b[3] = {-F[0], -F[1], -F[2]}, d[3];
    if (!solve3(J, b, d)) break;
    // Backtracking: a full Newton step from a poor start can overshoot into the sigmoid's
    // saturated region, where the Jacobian vanishes.
    bool accepted = false;
    for (double a = 1; a > 1e-4; a *= 0.5) {
      std::array<double, 3> cn = {c[0] + a * d[0], c[1] + a * d[1], c[2] + a * d[2]};
      if (std::max({std::abs(cn[0]), std::abs(cn[1]), std::abs(cn[2])}) > kMaxCoeff) continue;
      double Jn[3][3], Fn[3];
      double en = residual(cn, Jn, Fn);
      if (en < err) {
        c = cn;
        err = en;
        std::memcpy(J, Jn, sizeof J);
        std::memcpy(F, Fn, sizeof F);
        accepted = true;
        break;
      }
    }
    fit.iterations = it + 1;
    if (!accepted) break;
  }
  // The coefficients are kept in double, so F is the residual of exactly what the renderer gets.
  fit.poly = {c[0], c[1], c[2]};
  for (int k = 0; k < 3; ++k)
    fit.max_rel_error = std::max(fit.max_rel_error, target[k] > 0 ? std::abs(F[k] / target[k]) : inf);
  return fit;
}

SigmoidPolynomial rgb_to_sigmoid(Vec3 rgb) { return fit_sigmoid_exact(rgb).poly; }

namespace {
// Fits already made in this process, by value: a scene that names one image in two materials
// (fish.json: unlit and diffuse), or a dataset worker that loads the same scene per frame, fits
// each value once. Values only (the fit is a pure function of them), so the cache cannot change
// a pixel. Capped so a process that loads many HDR maps cannot grow it without bound.
using Key = std::array<uint32_t, 3>;
struct KeyHash {
  size_t operator()(const Key& k) const { return (size_t(k[0]) * 0x9E3779B97F4A7C15ull) ^ (size_t(k[1]) * 0xC2B2AE3D27D4EB4Full) ^ k[2]; }
};
std::mutex cache_mutex;
std::unordered_map<Key, SigmoidPolynomial, KeyHash> cache;
constexpr size_t kMaxCached = size_t(1) << 21;

Key key_of(Vec3 v) {
  Key k;
  std::memcpy(k.data(), &v.x, 4);
  std::memcpy(k.data() + 1, &v.y, 4);
  std::memcpy(k.data() + 2, &v.z, 4);
  return k;
}
}  // namespace

std::vector<SigmoidPolynomial> rgb_to_sigmoid_many(const std::vector<Vec3>& rgb) {
  // Distinct values by their bits (an 8-bit texture holds far fewer than it has texels).
  std::vector<uint32_t> order(rgb.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = uint32_t(i);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key_of(rgb[a]) < key_of(rgb[b]); });
  std::vector<uint32_t> first;  // index into `order` where each distinct value begins
  for (size_t i = 0; i < order.size(); ++i)
    if (i == 0 || key_of(rgb[order[i]]) != key_of(rgb[order[i - 1]])) first.push_back(uint32_t(i));
  std::vector<SigmoidPolynomial> fitted(first.size());
  std::vector<uint32_t> todo;  // distinct values not in the cache
  {
    std::lock_guard<std::mutex> lock(cache_mutex);
    for (size_t u = 0; u < first.size(); ++u) {
      auto it = cache.find(key_of(rgb[order[first[u]]]));
      if (it != cache.end()) fitted[u] = it->second;
      else todo.push_back(uint32_t(u));
    }
  }
  tbb::parallel_for(size_t(0), todo.size(), [&](size_t i) { fitted[todo[i]] = fit_sigmoid_exact(rgb[order[first[todo[i]]]]).poly; });
  {
    std::lock_guard<std::mutex> lock(cache_mutex);
    for (uint32_t u : todo) {
      if (cache.size() >= kMaxCached) break;
      cache.emplace(key_of(rgb[order[first[u]]]), fitted[u]);
    }
  }
  std::vector<SigmoidPolynomial> out(rgb.size());
  for (size_t u = 0; u < first.size(); ++u) {
    size_t end = u + 1 < first.size() ? first[u + 1] : order.size();
    for (size_t i = first[u]; i < end; ++i) out[order[i]] = fitted[u];
  }
  return out;
}

}  // namespace sweep
