// The PSF is accumulated over time steps (midpoint rule), each step depositing one instantaneous
// bokeh. Work is split into a fixed number of step chunks, independent of the thread count, each
// with its own accumulation buffer; the buffers are summed in chunk order, so results are
// bit-identical on any number of threads.
#include "camera/focus_sweep_psf.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <tbb/parallel_for.h>

#include "camera/radial_pixel_mass.h"
#include "renderer/error.h"

namespace sweep {
namespace {

constexpr int kMaxChunks = 32;
constexpr size_t kMaxChunkBytes = size_t(256) << 20;  // all chunk buffers together

// Signed: negative on the far side of focus, where the bokeh is point-reflected (x = (wt − s)u in the
// paper's Eq. 3). Only non-radial bokehs can tell.
double signed_bokeh_radius(const PsfParams& p, double t) { return 0.5 * p.A * (p.w * t - p.s); }

// What render_psf may cost, in CPU-seconds estimated before any of it is done (psf_seconds).
constexpr double kMaxPsfSeconds = 30;

// Adds one instantaneous bokeh (centre c, radius rho pixels, total mass `weight`) into `acc`.
class StepDepositor {
 public:
  StepDepositor(const PsfParams& p) : p_(p), ox_(p.width / 2), oy_(p.height / 2) {
    if (p.bokeh->radially_symmetric()) annuli_ = std::make_unique<RadialAnnuli>(*p.bokeh);
  }

  void deposit(double cx, double cy, double signed_rho, double weight, std::vector<double>& acc) const {
    double rho = std::abs(signed_rho);
    // Pixel index range touched: pixel i spans [i − ox − ½, i − ox + ½].
    int i0 = std::max(0, int(std::floor(cx - rho + ox_ + 0.5)));
    int i1 = std::min(p_.width - 1, int(std::floor(cx + rho + ox_ + 0.5)));
    int j0 = std::max(0, int(std::floor(cy - rho + oy_ + 0.5)));
    int j1 = std::min(p_.height - 1, int(std::floor(cy + rho + oy_ + 0.5)));
    if (rho <= 1e-9) {  // the in-focus instant: a delta into the pixel holding the centre
      int i = int(std::floor(cx + ox_ + 0.5)), j = int(std::floor(cy + oy_ + 0.5));
      if (i >= 0 && j >= 0 && i < p_.width && j < p_.height) acc[size_t(j) * p_.width + i] += weight;
      return;
    }
    if (i0 > i1 || j0 > j1) return;
    if (annuli_) {
      // Annuli at most 1 px wide (and thinner where F rises steeply, at the bowl's rim): the density
      // varies little across one, and halving it changed no test figure (it costs 25 % more time).
      auto a = annuli_->at_radius(rho, 1.0);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          double x0 = i - ox_ - 0.5 - cx, y0 = j - oy_ - 0.5 - cy;
          acc[size_t(j) * p_.width + i] += weight * radial_pixel_mass(a, x0, x0 + 1, y0, y0 + 1);
        }
      return;
    }
    deposit_point_sampled(cx, cy, signed_rho, weight, i0, i1, j0, j1, acc);
  }

 private:
  // Non-radial bokehs: the density at k × k points per pixel. When the whole bokeh lies inside the
  // grid the step is rescaled to its exact mass, which removes the point-sampling mass error; a
  // bokeh too small to hit any sample becomes a delta at its centre.
  void deposit_point_sampled(double cx, double cy, double signed_rho, double weight, int i0, int i1, int j0, int j1,
                             std::vector<double>& acc) const {
    int k = p_.supersample;
    double rho = std::abs(signed_rho);
    int nx = i1 - i0 + 1, ny = j1 - j0 + 1;
    std::vector<double> patch(size_t(nx) * ny, 0.0);
    double sum = 0, inv = 1 / signed_rho, cell = 1.0 / (k * k) * inv * inv;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        double m = 0;
        for (int b = 0; b < k; ++b)
          for (int a = 0; a < k; ++a) {
            double x = i - ox_ - 0.5 + (a + 0.5) / k - cx, y = j - oy_ - 0.5 + (b + 0.5) / k - cy;
            m += p_.bokeh->density({float(x * inv), float(y * inv)});
          }
        m *= cell;
        patch[size_t(j - j0) * nx + (i - i0)] = m;
        sum += m;
      }
    bool whole = cx - rho + ox_ + 0.5 >= 0 && cy - rho + oy_ + 0.5 >= 0 && cx + rho + ox_ + 0.5 < p_.width &&
                 cy + rho + oy_ + 0.5 < p_.height;
    if (whole && sum <= 0) {
      deposit(cx, cy, 0, weight, acc);
      return;
    }
    double scale = whole ? weight / sum : weight;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) acc[size_t(j) * p_.width + i] += scale * patch[size_t(j - j0) * nx + (i - i0)];
  }

  const PsfParams& p_;
  int ox_, oy_;
  std::unique_ptr<RadialAnnuli> annuli_;
};

void need(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

}  // namespace

void validate(const PsfParams& p) {
  need(p.bokeh != nullptr, "psf: no bokeh given");
  need(std::isfinite(p.A) && p.A >= 0, "psf: --A must be a finite number >= 0");
  need(std::isfinite(p.w), "psf: --w must be a finite number");
  need(std::isfinite(p.T) && p.T > 0, "psf: --T must be a finite number > 0");
  need(std::isfinite(p.s), "psf: --s must be a finite number");
  need(std::isfinite(p.m.x) && std::isfinite(p.m.y), "psf: --m must be two finite numbers");
  // 8192² doubles are 512 MB per accumulation buffer: beyond that a PSF is not what anyone wants.
  need(p.width >= 1 && p.height >= 1 && p.width <= 8192 && p.height <= 8192, "psf: --size must be in [1, 8192]");
  need(p.supersample >= 1 && p.supersample <= 64, "psf: --supersample must be in [1, 64]");
  need(p.time_steps >= 0 && p.time_steps <= 10000000, "psf: --time-steps must be in [0, 10^7] (0: automatic)");
}

std::vector<TimeStep> psf_time_steps(const PsfParams& p) {
  double a = -0.5 * p.T, b = 0.5 * p.T;
  // The instant of zero diameter, clamped into the exposure: steps march away from it in both
  // directions, so the step pattern is mirrored when (s, m) → (−s, −m) and the symmetries hold.
  double t0 = p.w != 0 ? std::clamp(p.s / p.w, a, b) : (p.s == 0 ? 0.0 : a);
  // Pixels per second the rim can move: the radius changes at A|w|/2, the centre at |m|.
  double rate = 0.5 * p.A * std::abs(p.w) + length(p.m);
  std::vector<std::pair<double, double>> intervals;  // (start, end) with start nearest to focus
  if (t0 < b) intervals.push_back({t0, b});
  if (t0 > a) intervals.push_back({t0, a});
  // Two Gauss-Legendre nodes per step: fourth order where the integrand is smooth in t (its
  // Fourier transform is, which is what the OTF comparisons see); where a rim crosses a pixel the
  // pixel's mass has a kink in t and any rule is first order in the step.
  const double g = 0.5 / std::sqrt(3.0);
  std::vector<TimeStep> steps;
  auto add = [&](double t_lo, double t_hi) {
    double mid = 0.5 * (t_lo + t_hi), dt = t_hi - t_lo;
    steps.push_back({mid - g * dt, 0.5 * dt / p.T});
    steps.push_back({mid + g * dt, 0.5 * dt / p.T});
  };
  for (auto [from, to] : intervals) {
    double len = std::abs(to - from), dir = to > from ? 1 : -1;
    if (p.time_steps > 0 || rate == 0) {  // uniform steps, as many as asked (shared by length)
      int n = p.time_steps > 0 ? std::max(1, int(std::lround(p.time_steps * len / p.T))) : 1;
      for (int i = 0; i < n; ++i) add(std::min(from + dir * len * i / n, from + dir * len * (i + 1) / n),
                                      std::max(from + dir * len * i / n, from + dir * len * (i + 1) / n));
      continue;
    }
    // Automatic: the rim moves at most kAutoStepPixels per step for large bokehs and 1/16 of the
    // radius (at least 1/16 px) for small ones, whose sharp cores dominate the fine detail.
    double done = 0;
    while (done < len) {
      // A huge A·w, |m| or T (or a T so large that a step no longer advances `done`) would make
      // this loop run out of memory or never end: refuse it like an out-of-range flag.
      if (steps.size() > 10000000)
        throw InputError("psf: the exposure needs more than 10^7 automatic time steps (A, w, m or T too large)");
      double rho = 0.5 * p.A * std::abs(p.w * (from + dir * done) - p.s);
      double px = std::clamp(rho / 16, 1.0 / 16, PsfParams::kAutoStepPixels);
      double dt = std::min(px / rate, len - done);
      if (len - done - dt < 1e-3 * dt) dt = len - done;  // no sliver step at the end
      double t1 = from + dir * done, t2 = from + dir * (done + dt);
      add(std::min(t1, t2), std::max(t1, t2));
      done += dt;
    }
  }
  return steps;
}

// The CPU-seconds render_psf will take, from the pixels the steps' bokehs cover (clipped to the grid
// as deposit() clips them): about 0.23 µs a pixel for a radial bokeh (the bowl's annuli; the disc's
// single annulus is cheaper) and 40 ns a point sample for the others (measured on this machine
// kind: bowl A = 1000 on 513², polygon:5 A = 300 on 513²).
static double psf_seconds(const PsfParams& p, const std::vector<TimeStep>& steps) {
  const double ox = p.width / 2, oy = p.height / 2;
  const double per_pixel = p.bokeh->radially_symmetric() ? 0.23e-6 : 40e-9 * p.supersample * p.supersample;
  double pixels = 0;
  for (const TimeStep& st : steps) {
    double rho = std::abs(signed_bokeh_radius(p, st.t)), cx = p.m.x * st.t, cy = p.m.y * st.t;
    double nx = std::min(cx + rho + ox + 0.5, double(p.width)) - std::max(cx - rho + ox + 0.5, 0.0) + 1;
    double ny = std::min(cy + rho + oy + 0.5, double(p.height)) - std::max(cy - rho + oy + 0.5, 0.0) + 1;
    if (nx > 0 && ny > 0) pixels += nx * ny;
  }
  return pixels * per_pixel;
}

Image render_psf(const PsfParams& p) {
  validate(p);
  auto steps = psf_time_steps(p);
  // A bokeh of thousands of pixels swept over a large grid (psf --A 5000) would run for hours.
  if (double secs = psf_seconds(p, steps); secs > kMaxPsfSeconds) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "psf: A = %g, |w| = %g, T = %g on a %dx%d grid (supersample %d) needs about %.3g CPU-seconds "
                  "(at most %.0f): lower A, w, T, --size or --supersample",
                  p.A, std::abs(p.w), p.T, p.width, p.height, p.supersample, secs, kMaxPsfSeconds);
    throw InputError(msg);
  }
  size_t npx = size_t(p.width) * p.height;
  int chunks = int(std::clamp<size_t>(kMaxChunkBytes / (npx * sizeof(double)), 1, kMaxChunks));
  chunks = std::min<int>(chunks, int(steps.size()));
  std::vector<std::vector<double>> acc(chunks);
  StepDepositor depositor(p);
  tbb::parallel_for(0, chunks, [&](int c) {
    acc[c].assign(npx, 0.0);
    size_t s0 = steps.size() * c / chunks, s1 = steps.size() * (c + 1) / chunks;
    for (size_t k = s0; k < s1; ++k) {
      double t = steps[k].t;
      depositor.deposit(p.m.x * t, p.m.y * t, signed_bokeh_radius(p, t), steps[k].weight, acc[c]);
    }
  });
  Image img(p.width, p.height, {"Y"});
  double captured = 0;
  for (size_t i = 0; i < npx; ++i) {
    double v = 0;
    for (int c = 0; c < chunks; ++c) v += acc[c][i];  // fixed order: deterministic
    img.data[i] = float(v);
    captured += v;
  }
  auto& md = img.metadata;
  md["sweep:psf.bokeh"] = p.bokeh_spec.empty() ? p.bokeh->name() : p.bokeh_spec;
  md["sweep:psf.bokeh_params"] = p.bokeh->describe().dump();
  md["sweep:psf.bokeh_efficiency"] = p.bokeh->efficiency();
  md["sweep:psf.A"] = p.A;
  md["sweep:psf.w"] = p.w;
  md["sweep:psf.T"] = p.T;
  md["sweep:psf.s"] = p.s;
  md["sweep:psf.m_x"] = p.m.x;
  md["sweep:psf.m_y"] = p.m.y;
  md["sweep:psf.width"] = p.width;
  md["sweep:psf.height"] = p.height;
  md["sweep:psf.origin_x"] = p.width / 2;
  md["sweep:psf.origin_y"] = p.height / 2;
  md["sweep:psf.supersample"] = p.supersample;
  md["sweep:psf.time_steps"] = int(steps.size());
  md["sweep:psf.captured_fraction"] = captured;
  md["sweep:psf.normalisation"] = "unit sum: (1/T) * integral of the unit-volume bokeh over the exposure";
  md["sweep:psf.convention"] = "pixel centres at integer offsets from the origin pixel; x right, y down; bokeh centre at +m*t";
  md["sweep:psf.units"] = "A px per unit slope, w slope/s, T s, s slope, m px/s";
  return img;
}

}  // namespace sweep
