// The polygonal iris: uniform over a regular N-gon, checked with exact bin masses obtained by
// clipping the polygon against each bin (Sutherland–Hodgman), so no edge is point sampled.
#include <catch2/catch.hpp>

#include <vector>

#include "tests/camera/bokeh_checks.h"

using namespace sweep;
using namespace sweep::test;

namespace {

using Poly = std::vector<std::array<double, 2>>;

// Keeps the part of a convex polygon where coordinate `axis` is >= bound (sign +1) or <= bound (-1).
Poly clip(const Poly& in, int axis, double bound, double sign) {
  Poly out;
  for (size_t i = 0; i < in.size(); ++i) {
    auto a = in[i], b = in[(i + 1) % in.size()];
    double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      double t = da / (da - db);
      out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
    }
  }
  return out;
}

double area(const Poly& p) {
  double s = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    auto a = p[i], b = p[(i + 1) % p.size()];
    s += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * std::abs(s);
}

Poly regular_polygon(int n, double rotation_deg) {
  Poly p;
  for (int k = 0; k < n; ++k) {
    double a = rotation_deg * kPiD / 180 + 2 * kPiD * k / n;
    p.push_back({std::cos(a), std::sin(a)});
  }
  return p;
}

}  // namespace

TEST_CASE("polygon bokeh samples the N-gon uniformly", "[bokeh][chi2]") {
  struct Case { int blades; double rotation; };
  for (Case c : {Case{6, 0}, Case{5, 17}, Case{3, -40}}) {
    json j = {{"type", "polygon"}, {"blades", c.blades}, {"rotation", c.rotation}};  // Params keeps a reference
    Params p(j, "", "bokeh");
    auto b = make_bokeh(p);
    Poly poly = regular_polygon(c.blades, c.rotation);
    double total = area(poly);
    Pcg32 rng(31 + c.blades);
    Chi2Domain d{-1, 1, -1, 1, 24, 24};
    auto r = chi2_test(d, kBokehSamples, [&]() -> std::optional<Vec2> { return b->sample({rng.next_float(), rng.next_float()}).p; },
                       [&](double x0, double x1, double y0, double y1) {
                         return area(clip(clip(clip(clip(poly, 0, x0, 1), 0, x1, -1), 1, y0, 1), 1, y1, -1)) / total;
                       });
    std::printf("[chi2] polygon:%d rot %g: %s\n", c.blades, c.rotation, r.summary().c_str());
    INFO("blades " << c.blades << ": " << r.summary());
    CHECK(r.p_value > kBokehAlpha);
    // Efficiency is the polygon's area over the disc's, (N/2)sin(2π/N)/π; weights carry it. The
    // closed form against the shoelace area: double rounding (1e-9); weights are floats (1e-6).
    CHECK(b->efficiency() == Approx(total / kPiD).epsilon(1e-9));
    CHECK(mean_weight(*b, 37) == Approx(total / kPiD).epsilon(1e-6));
    // Density is 1/area inside, 0 outside: at the centre, and just outside a vertex.
    CHECK(b->density({0.f, 0.f}) == Approx(1 / total).epsilon(1e-9));
    double a = c.rotation * kPiD / 180;
    CHECK(b->density({float(1.01 * std::cos(a)), float(1.01 * std::sin(a))}) == 0);
  }
}

TEST_CASE("polygon bokeh rejects fewer than 3 blades", "[bokeh][cli]") {
  CHECK_THROWS_AS(make_bokeh_from_spec("polygon:2"), InputError);
  CHECK(make_bokeh_from_spec("polygon:8")->describe()["blades"] == 8);
}
