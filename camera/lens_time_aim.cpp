#include "camera/lens_time_aim.h"

#include <cmath>

#include "renderer/sampler.h"
#include "renderer/sampling.h"

namespace sweep {
namespace {

// The inverse of G(x) = x·arccos(x) − √(1 − x²) + 1, the radial CDF of q in units of R.
double inverse_arccos_radial_cdf(double v) {
  // G is increasing (G' = arccos x >= 0) and concave (G'' = −1/√(1 − x²)); Newton from below, safeguarded by a
  // bracket, converges in a few steps to double precision.
  v = std::clamp(v, 0.0, 1.0);
  double lo = 0, hi = 1, x = std::min(1.0, v * 2 / kPiD);
  for (int i = 0; i < 60; ++i) {
    const double g = x * std::acos(x) - std::sqrt(std::max(0.0, 1 - x * x)) + 1 - v;
    if (g < 0) lo = x; else hi = x;
    const double dg = std::acos(x);
    double next = dg > 0 ? x - g / dg : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) < 1e-15) return next;
    x = next;
  }
  return x;
}

// q's radius in units of R, as a piecewise-linear inverse CDF through kKnots + 1 exact points of
// G⁻¹: cheap (no Newton steps in the sample loop), and exact, because the weight uses the density
// this table realises (piecewise constant in the radius, segment k's Δv/Δx), not the arccos it
// approximates.
constexpr int kKnots = 1024;
struct RadiusTable {
  double x[kKnots + 1];
  RadiusTable() {
    for (int k = 0; k <= kKnots; ++k) x[k] = inverse_arccos_radial_cdf(double(k) / kKnots);
    x[kKnots] = 1;
  }
};
const RadiusTable kRadius;

}  // namespace

AimedLensTime sample_aimed_lens_time(const Bokeh& bokeh, const LensTimeAim& aim, Vec2 u_image, float u_line) {
  const double c0 = -aim.tau_s, c1 = 1 - aim.tau_s;  // c = τ − τ_s over the exposure
  const double mu_x = aim.mu.x, mu_y = aim.mu.y;
  AimedLensTime out{{0, 0}, 0.5f, 0};

  // The direction ŵ of the image offset w = ρ·ŵ (the concentric map's angle, uniform and
  // independent of its r², which places ρ).
  const Vec2 d = sample_disk_concentric(u_image);
  const double r2 = double(d.x) * d.x + double(d.y) * d.y;
  const double dl = std::sqrt(r2);
  double wx = dl > 0 ? d.x / dl : 1.0, wy = dl > 0 ? d.y / dl : 0.0;
  // From |μ| = 1 on the disc D(μ, 1) of v = p + μ leaves the origin, and the reachable offsets lie
  // in the cones of half-angle asin(1/|μ|) about +μ̂ (c > 0) and −μ̂ (c < 0): the angle is mapped
  // onto those arcs, uniformly, and q's density rises by 2π over their total length.
  double angle_scale = 1;  // q's angular density over the uniform one's, 1/(2π)
  const double mu2 = mu_x * mu_x + mu_y * mu_y;
  if (mu2 >= 1) {
    const double half = std::asin(1 / std::sqrt(mu2)), phi = std::atan2(mu_y, mu_x);
    double centre[2];
    int arcs = 0;
    if (c1 > 0) centre[arcs++] = phi;
    if (c0 < 0) centre[arcs++] = phi + kPiD;
    const double t = (std::atan2(double(d.y), double(d.x)) + kPiD) / (2 * kPiD) * arcs;
    const int a = std::min(arcs - 1, int(t));
    const double theta = centre[a] - half + 2 * half * std::clamp(t - a, 0.0, 1.0);
    wx = std::cos(theta), wy = std::sin(theta);
    angle_scale = 2 * kPiD / (arcs * 2 * half);
  }
  // How far the reachable offsets extend along ŵ: c·v with v in the bokeh's disc D(μ, 1), c > 0
  // along +ŵ and c < 0 along −ŵ, so R = max(c1·f(ŵ), −c0·f(−ŵ)) with f the far end of the ray
  // from the origin through D(μ, 1). Scaling q's radius by R fits the support exactly (a fast
  // point's image is long and thin, a point in focus at an end of the exposure one-sided).
  auto far_end = [&](double ux, double uy) {
    const double b = ux * mu_x + uy * mu_y, disc = b * b - (mu_x * mu_x + mu_y * mu_y) + 1;
    return disc >= 0 ? std::max(0.0, b + std::sqrt(disc)) : 0.0;
  };
  const double R = std::max(c1 > 0 ? c1 * far_end(wx, wy) : 0.0, c0 < 0 ? -c0 * far_end(-wx, -wy) : 0.0);
  if (!(R > 0)) return out;  // no lens-time point images along ŵ
  const double vk = std::min(r2, 1.0) * kKnots;
  const int k = std::min(kKnots - 1, int(vk));
  const double x = kRadius.x[k] + (vk - k) * (kRadius.x[k + 1] - kRadius.x[k]);
  const double radial_density = 1 / (kKnots * (kRadius.x[k + 1] - kRadius.x[k]));  // dv/dx on segment k
  const double rho = std::max(x, 1e-12) * R;  // ρ = 0 has probability 0; keep 1/ρ finite

  // The line v = ŵ·ℓ meets the bokeh centred at μ along a chord at distance dp from μ; X = ℓ − ℓ0.
  const double dp = std::abs(wx * mu_y - wy * mu_x), l0 = wx * mu_x + wy * mu_y;
  if (dp >= 1) return out;
  auto mass_to = [&](double l) { return bokeh.chord_integral(dp, l - l0); };
  // The ℓ that give c in [c0, c1] (c = ρ/ℓ), each traversed from its upper end downwards, which is
  // the order of increasing c, so u_line runs forward in time.
  const double inf = std::numeric_limits<double>::infinity();
  struct Segment { double lo, hi; };
  Segment seg[2];
  int n = 0;
  if (c0 < 0 && c1 > 0) {
    seg[n++] = {-inf, rho / c0};
    seg[n++] = {rho / c1, inf};
  } else if (c0 >= 0) {
    seg[n++] = {rho / c1, c0 > 0 ? rho / c0 : inf};
  } else {
    seg[n++] = {c1 < 0 ? rho / c1 : -inf, rho / c0};
  }
  double top[2] = {0, 0}, m[2] = {0, 0}, total = 0;
  for (int i = 0; i < n; ++i) {
    top[i] = mass_to(seg[i].hi);
    total += m[i] = std::max(0.0, top[i] - mass_to(seg[i].lo));
  }
  if (!(total > 0)) return out;

  double s = double(u_line) * total;
  int i = 0;
  while (i + 1 < n && s > m[i]) s -= m[i++];
  const double X = bokeh.chord_inverse(dp, top[i] - std::min(s, m[i]));
  const double l = l0 + X;
  if (l == 0) return out;
  const double c = rho / l;
  double px = wx * l - mu_x, py = wy * l - mu_y;
  const double pr = std::hypot(px, py);
  if (pr > 1) px /= pr, py /= pr;  // rounding at the rim
  out.p = {float(px), float(py)};
  out.time = std::clamp(float(aim.tau_s + c), 0.f, kOneMinusEpsilon);
  // K(w)/q(w) = (total/ρ) / (angle_scale·f(x)/(2π R ρ)), f the radial density in units of R.
  out.weight = 2 * kPiD * R * total / (radial_density * angle_scale);
  return out;
}

double aimed_weight_second_moment(const Bokeh& bokeh, const LensTimeAim& aim) {
  thread_local uint64_t last_bokeh = 0;  // Bokeh::instance_id(): an address could be reused
  thread_local double last_tau = 0, last_mu_x = 0, last_mu_y = 0, last_moment = 0;
  if (last_bokeh == bokeh.instance_id() && last_tau == aim.tau_s && last_mu_x == aim.mu.x && last_mu_y == aim.mu.y) return last_moment;
  constexpr int n = 256;
  double sum = 0;
  for (uint32_t i = 0; i < n; ++i) {
    // Sobol' dimensions 0 and 1, shifted to cell centres: a (0, 8, 2)-net.
    const Vec2 u{float((sobol_dim0(i) >> 8) * 0x1p-24 + 0.5 / n), float((sobol_dim1(i) >> 8) * 0x1p-24 + 0.5 / n)};
    const double w = sample_aimed_lens_time(bokeh, aim, u, 0.5f).weight;
    sum += w * w;
  }
  last_bokeh = bokeh.instance_id(), last_tau = aim.tau_s, last_mu_x = aim.mu.x, last_mu_y = aim.mu.y, last_moment = sum / n;
  return last_moment;
}

}  // namespace sweep
