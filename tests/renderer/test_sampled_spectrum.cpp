// SampledSpectrum keeps its four values in one __m128 (renderer/spectrum.h): its SSE arithmetic
// and tests must say what the scalar definitions say, lane by lane, including 0, -0, ±∞ and NaN in
// any lane. to_xyz reads interleaved CMF rows: it must equal the sum of the scalar lookups. And a
// mesh hit's geometric normal, read from the table the Embree build fills, must be the one the
// triangle's vertices give, for a mesh built and for a transformed copy of it.
#include <catch2/catch.hpp>

#include <immintrin.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "renderer/embree_scene.h"
#include "renderer/sampler.h"
#include "renderer/shape.h"
#include "renderer/spectrum.h"

using namespace sweep;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

SampledSpectrum spec(float a, float b, float c, float d) {
  SampledSpectrum s;
  s[0] = a, s[1] = b, s[2] = c, s[3] = d;
  return s;
}
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }
}  // namespace

TEST_CASE("SampledSpectrum arithmetic equals the scalar operations lane by lane", "[spectrum]") {
  Pcg32 rng(7);
  for (int k = 0; k < 1000; ++k) {
    float a[4], b[4];
    for (int i = 0; i < 4; ++i) a[i] = 100 * (rng.next_float() - 0.5f), b[i] = 100 * (rng.next_float() - 0.5f);
    if (k % 7 == 0) b[k % 4] = 0;  // a zero divisor in some lane
    SampledSpectrum x = spec(a[0], a[1], a[2], a[3]), y = spec(b[0], b[1], b[2], b[3]);
    const float s = rng.next_float() * 3;
    SampledSpectrum sum = x + y, diff = x - y, prod = x * y, scaled = x * s, left = s * x, q = x.safe_div(y);
    SampledSpectrum acc = x;
    acc *= y;
    acc += y;
    acc -= x;
    for (int i = 0; i < 4; ++i) {
      CHECK(same_bits(sum[i], a[i] + b[i]));
      CHECK(same_bits(diff[i], a[i] - b[i]));
      CHECK(same_bits(prod[i], a[i] * b[i]));
      CHECK(same_bits(scaled[i], a[i] * s));
      CHECK(same_bits(left[i], a[i] * s));
      CHECK(same_bits(q[i], b[i] != 0 ? a[i] / b[i] : 0.f));
      const float m = a[i] * b[i];
      const float r = m + b[i];
      CHECK(same_bits(acc[i], r - a[i]));
    }
    CHECK(x.max() == std::max({a[0], a[1], a[2], a[3]}));
    CHECK(x.average() == (a[0] + a[1] + a[2] + a[3]) / 4);
  }
}

TEST_CASE("SampledSpectrum arithmetic on 0, -0, infinities and NaN equals the scalar operations", "[spectrum]") {
  const float special[] = {0.f, -0.f, kInf, -kInf, kNaN, 1.f, -2.5f, 1e-45f};
  for (float a : special)
    for (float b : special)
      for (int lane = 0; lane < 4; ++lane) {
        SampledSpectrum x(1.f), y(3.f);
        x[lane] = a, y[lane] = b;
        CHECK(same_bits((x + y)[lane], a + b));
        CHECK(same_bits((x - y)[lane], a - b));
        CHECK(same_bits((x * y)[lane], a * b));
        CHECK(same_bits((x * b)[lane], a * b));
        CHECK(same_bits(x.safe_div(y)[lane], b != 0 ? a / b : 0.f));
        CHECK(same_bits((x + y)[(lane + 1) % 4], 4.f));  // the other lanes untouched
      }
}

TEST_CASE("SampledSpectrum tests see 0, -0, infinities and NaN in every lane", "[spectrum]") {
  // Denormals as IEEE defines them: a render run earlier on this thread leaves flush-to-zero and
  // denormals-are-zero set (the render loop sets them for Embree), under which 1e-45 is 0.
  const unsigned csr = _mm_getcsr();
  _mm_setcsr(csr & ~0x8040u);
  struct Restore {
    unsigned csr;
    ~Restore() { _mm_setcsr(csr); }
  } restore{csr};
  CHECK(SampledSpectrum(0.f).is_black());
  CHECK(SampledSpectrum().is_black());
  CHECK(spec(-0.f, 0.f, -0.f, 0.f).is_black());
  CHECK(SampledSpectrum(1.f).is_finite());
  CHECK(spec(-3e38f, 3e38f, 0, -0.f).is_finite());
  for (int lane = 0; lane < 4; ++lane) {
    for (float bad : {kInf, -kInf, kNaN}) {
      SampledSpectrum s(0.5f), z(0.f);  // the other lanes finite; or black, so that only `bad` decides
      s[lane] = bad;
      z[lane] = bad;
      CHECK_FALSE(s.is_finite());
      CHECK_FALSE(z.is_finite());
      CHECK_FALSE(z.is_black());  // NaN is not 0: an unordered compare would call it black
    }
    SampledSpectrum tiny(0.f);
    tiny[lane] = 1e-45f;  // the smallest denormal is not black
    CHECK_FALSE(tiny.is_black());
    // safe_div: 0/0 and x/0 give 0; a NaN divisor is not 0, so its quotient is NaN.
    SampledSpectrum num(2.f), den(4.f);
    den[lane] = 0;
    SampledSpectrum q = num.safe_div(den);
    CHECK(q[lane] == 0);
    CHECK(q[(lane + 1) % 4] == 0.5f);
    den[lane] = -0.f;  // -0 == 0: also 0, not -inf
    CHECK(num.safe_div(den)[lane] == 0);
    CHECK_FALSE(std::signbit(num.safe_div(den)[lane]));
    den[lane] = kNaN;
    CHECK(std::isnan(num.safe_div(den)[lane]));
    SampledSpectrum zero(0.f);
    den[lane] = 0;
    CHECK(zero.safe_div(den)[lane] == 0);
  }
}

TEST_CASE("to_xyz equals the scalar CMF lookups summed over the wavelengths", "[spectrum]") {
  Pcg32 rng(11);
  const double norm = 1.0 / (kNumWavelengths * cie_y_integral());
  for (int k = 0; k < 2000; ++k) {
    SampledWavelengths w = SampledWavelengths::sample_visible(rng.next_float());
    if (k % 5 == 0) w.terminate_secondary();
    if (k == 1) w.lambda = {360.f, 830.f, 359.99f, 830.01f};  // the table's ends and just outside
    if (k == 1) w.pdf = {0.01f, 0.01f, 0.01f, 0.01f};
    SampledSpectrum L = spec(rng.next_float(), rng.next_float() * 5, rng.next_float(), rng.next_float() * 0.1f);
    double X = 0, Y = 0, Z = 0, aX = 0, aY = 0, aZ = 0;  // the sums, and the sums of |terms|
    for (int i = 0; i < 4; ++i) {
      if (w.pdf[i] == 0) continue;
      const double v = double(L[i]) / w.pdf[i];
      const double x = v * cie_x(w.lambda[i]), y = v * cie_y(w.lambda[i]), z = v * cie_z(w.lambda[i]);
      X += x, Y += y, Z += z, aX += std::abs(x), aY += std::abs(y), aZ += std::abs(z);
    }
    const Vec3 xyz = to_xyz(L, w);
    // Float against double, each component on its own. to_xyz rounds at most 9 times on a term's
    // way (the quotient, 1 − a, (1 − a)·t0, the FMA, the product, two additions, the float norm,
    // the last multiply) and the scalar lookups of the reference 3 times, each by 2^-24 relative at
    // most: 16 float ulps of the component's sum of |terms| bounds it. A wrong row, weight or lane
    // errs by a share of a term, orders of magnitude more.
    auto close = [](double got, double want, double abs_sum) { return std::abs(got - want) <= 16 * 0x1p-24 * abs_sum; };
    CHECK(close(xyz.x, X * norm, aX * norm));
    CHECK(close(xyz.y, Y * norm, aY * norm));
    CHECK(close(xyz.z, Z * norm, aZ * norm));
  }
}

TEST_CASE("a mesh hit's geometric normal is its triangle's, before and after the Embree build", "[shape]") {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}, {3, 1, 1}};
  mesh->indices = {0, 1, 2, 1, 3, 4, 4, 2, 0};
  auto expected = [](const TriangleMesh& m, int prim) {
    const Vec3 &p0 = m.positions[m.indices[3 * prim]], &p1 = m.positions[m.indices[3 * prim + 1]],
               &p2 = m.positions[m.indices[3 * prim + 2]];
    return normalize(cross(p1 - p0, p2 - p0));
  };
  auto check_all = [&](const TriangleMesh& m) {
    for (int prim = 0; prim < 3; ++prim) {
      const Vec3 ng = m.hit_data({0, 0, 5}, {0, 0, -1}, 1, prim, 0.25f, 0.25f).ng, want = expected(m, prim);
      CHECK(ng.x == want.x);
      CHECK(ng.y == want.y);
      CHECK(ng.z == want.z);
    }
  };
  check_all(*mesh);  // no table yet: computed from the vertices
  RTCGeometry g = mesh->make_geometry(embree_device());
  rtcReleaseGeometry(g);
  check_all(*mesh);  // read from the table the build filled
  // A transformed copy moves its vertices: the copy must not answer with the original's normals.
  Affine xf = Affine::rotate(40.f, {1, 2, 3});
  auto moved = std::static_pointer_cast<const TriangleMesh>(mesh->transformed(xf));
  check_all(*moved);
  CHECK(moved->hit_data({0, 0, 5}, {0, 0, -1}, 1, 0, 0.25f, 0.25f).ng.z != mesh->hit_data({0, 0, 5}, {0, 0, -1}, 1, 0, 0.25f, 0.25f).ng.z);
  RTCGeometry g2 = moved->make_geometry(embree_device());
  rtcReleaseGeometry(g2);
  check_all(*moved);
}
