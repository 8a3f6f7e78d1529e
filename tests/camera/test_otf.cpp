// The continuous focus-sweep OTF against the paper's closed forms (Eq. 6, 13), against the
// transform of generated pixel PSFs, the numeric bokeh transforms against closed forms, and the
// figures of merit against Table 1.
#include <catch2/catch.hpp>

#include <cstdio>

#include "camera/mtf_figures.h"
#include "tests/camera/psf_test_util.h"

using namespace sweep;
using namespace sweep::test;

namespace {

// A bokeh that behaves like another but hides its name (and optionally its radial symmetry), so
// BokehTransform must take its numeric path (Hankel table or Fourier slice) for a known answer.
class Disguised final : public Bokeh {
 public:
  Disguised(std::unique_ptr<Bokeh> b, bool radial) : b_(std::move(b)), radial_(radial) {}
  std::string name() const override { return "disguised_" + b_->name(); }
  BokehSample sample(Vec2 u) const override { return b_->sample(u); }
  double density(Vec2 p) const override { return b_->density(p); }
  double efficiency() const override { return b_->efficiency(); }
  bool radially_symmetric() const override { return radial_; }
  double radial_cdf(double r) const override { return b_->radial_cdf(r); }

 private:
  std::unique_ptr<Bokeh> b_;
  bool radial_;
};

}  // namespace

TEST_CASE("numeric bokeh transforms match the closed forms", "[otf]") {
  Disguised bowl(make_bokeh_from_spec("bowl"), true), disc(make_bokeh_from_spec("disc"), false);
  BokehTransform hankel(bowl, 0, 30), slice(disc, 0.4, 30);
  double worst_h = 0, worst_s = 0;
  for (double q = 0; q <= 30; q += 0.137) {
    worst_h = std::max(worst_h, std::abs(hankel(q) - sinc(2 * kPiD * q)));
    worst_s = std::max(worst_s, std::abs(slice(q) - jinc(2 * kPiD * q)));
  }
  INFO("Hankel vs sinc: " << worst_h << ", slice vs jinc: " << worst_s);
  // Hankel: 1024 Gauss-Legendre nodes in u = F(r) (the bowl's r(u) is smooth), table spacing 0.01
  // with cubic interpolation: ~1e-5.
  CHECK(worst_h < 1e-4);
  // Slice: a 1024² midpoint grid cuts the disc's edge into steps of 1/512; at q <= 30 that perturbs
  // the transform by about 1e-3.
  CHECK(worst_s < 5e-3);
  CHECK(std::abs(hankel(0) - 1.0) < 1e-6);  // Gauss-Legendre weights sum to 1: rounding only
}

TEST_CASE("clipped bowl transform matches its decomposition into bowl part and annulus", "[otf]") {
  // ψ̂(q)·π·η = α·π·[sinc(k) − ∫₀^{α/2} J₀(k√(1 − v²)) dv] + π·[jinc(k) − r_c²·jinc(k r_c)], k = 2πq:
  // the bowl restricted to r < r_c (its tail substituted by r² = 1 − v²) plus the open annulus.
  const double alpha = 0.5, eta = alpha - alpha * alpha / 4, rc = std::sqrt(1 - alpha * alpha / 4);
  auto b = make_bokeh_from_spec("clipped_bowl");
  BokehTransform t(*b, 0, 20);
  double worst = 0;
  for (double q : {0.0, 0.3, 1.1, 2.7, 5.0, 9.3, 17.0}) {
    double k = 2 * kPiD * q, tail = 0;
    const int n = 4000;  // midpoint rule on a smooth integrand over [0, 1/4]: error ~1e-8
    for (int i = 0; i < n; ++i) {
      double v = (i + 0.5) / n * alpha / 2;
      tail += std::cyl_bessel_j(0.0, k * std::sqrt(1 - v * v)) * alpha / 2 / n;
    }
    double expected = (alpha * (sinc(k) - tail) + (jinc(k) - rc * rc * jinc(k * rc))) / eta;
    worst = std::max(worst, std::abs(t(q) - expected));
  }
  INFO(worst);
  // The Hankel path through a CDF with a kink at r_c (not a panel boundary): ~1e-4.
  CHECK(worst < 1e-3);
}

TEST_CASE("continuous OTF approaches Eq. (6) and Eq. (13) for a long exposure", "[otf]") {
  // A = 100, w = 1, |f| = 0.1 as the paper; interior points |s| <= 3 (the sweep passes s at
  // t = s/w, at least 5 s from the exposure ends at T = 16) and |m_par| <= 0.7·Aw/2.
  for (const char* name : {"disc", "bowl"}) {
    std::shared_ptr<const Bokeh> b = make_bokeh_from_spec(name);
    double worst16 = 0, worst4 = 0;
    for (auto [s, m] : {std::pair{0.0, 0.0}, std::pair{2.0, 20.0}, std::pair{-3.0, -35.0}, std::pair{1.0, -10.0}}) {
      auto closed = *mtf2_closed_form(name, 100, 1, 0.1, m);
      FocusSweepOtf long_exposure(b, {100, 1, 16, 0.1, 0, 3});
      worst16 = std::max(worst16, std::abs(long_exposure.mtf2_paper(s, m) / closed - 1));
      if (std::abs(s) < 1.5) {
        FocusSweepOtf short_exposure(b, {100, 1, 4, 0.1, 0, 3});
        worst4 = std::max(worst4, std::abs(short_exposure.mtf2_paper(s, m) / closed - 1));
      }
    }
    std::printf("[otf] %s: max relative |OTF|^2 deviation from the closed form: %.4f at T = 16, %.4f at T = 4\n",
                name, worst16, worst4);
    INFO(name << ": T=16 " << worst16 << ", T=4 " << worst4);
    // The closed forms assume T → ∞; the truncated exposure leaves the tails of the jinc/sinc in t
    // (decaying like 1/t for the bowl) uncounted: a few percent at 5 s from the ends, and shrinking
    // with T.
    CHECK(worst16 < 0.05);
    CHECK(worst16 < worst4);
  }
}

namespace {
// The DFT of a pixel PSF sees the continuous transform times the pixel box at f and at its aliases
// f + k (k integer vectors): Σ_k Φ̂(f + k)·sinc(π(fx + kx))·sinc(π(fy + ky)). Aliases |k|∞ <= 1.
std::complex<double> aliased_transform(std::shared_ptr<const Bokeh> b, double A, double w, double T, double s,
                                       Vec2 m, double fx, double fy, int k_max) {
  std::complex<double> sum = 0;
  for (int ky = -k_max; ky <= k_max; ++ky)
    for (int kx = -k_max; kx <= k_max; ++kx) {
      double gx = fx + kx, gy = fy + ky, g = std::hypot(gx, gy);
      FocusSweepOtf otf(b, {A, w, T, g, std::atan2(gy, gx), std::abs(s)});
      double m_par = (m.x * gx + m.y * gy) / g;
      sum += otf.normalised(s, m_par) * sinc(kPiD * gx) * sinc(kPiD * gy);
    }
  return sum;
}
}  // namespace

TEST_CASE("continuous OTF matches the transform of the pixel PSF at low frequency", "[otf][psf]") {
  // A = 40, T = 2: bokeh radius <= 25 px, |m|T/2 <= 10 px, so an 81 px grid holds the PSF.
  double worst = 0, worst_raw = 0, worst_aliased = 0;
  for (const char* name : {"disc", "bowl", "clipped_bowl"}) {
    std::shared_ptr<const Bokeh> b = make_bokeh_from_spec(name);
    bool closed_form = std::string(name) != "clipped_bowl";  // aliases need cheap transforms
    for (double angle : {0.0, 0.5}) {
      for (double f : {0.03, 0.06}) {
        FocusSweepOtf otf(b, {40, 1, 2, f, angle, 0.5});
        for (auto [s, m] : {std::pair{0.0, 0.0}, std::pair{0.25, 8.0}, std::pair{-0.5, -5.0}}) {
          Vec2 mv{float(m * std::cos(angle)), float(m * std::sin(angle))};
          auto pp = psf_params(name, 40, 1, 2, s, mv, 81);
          auto img = render_psf(pp);
          double fx = f * std::cos(angle), fy = f * std::sin(angle);
          double box = std::norm(sinc(kPiD * fx) * sinc(kPiD * fy));
          double dft = std::norm(pixel_psf_transform(img, fx, fy)), cont = std::norm(otf.normalised(s, m));
          worst = std::max(worst, std::abs(dft / (box * cont) - 1));
          worst_raw = std::max(worst_raw, std::abs(dft / cont - 1));
          if (closed_form) {
            double al = std::norm(aliased_transform(b, 40, 1, 2, s, mv, fx, fy, 1));
            worst_aliased = std::max(worst_aliased, std::abs(dft / al - 1));
          }
        }
      }
    }
  }
  std::printf("[otf] pixel-PSF DFT vs continuous |OTF|^2 at f <= 0.06: max relative difference %.5f raw, %.5f after "
              "the pixel box, %.5f after the box and the 8 nearest aliases (disc, bowl)\n", worst_raw, worst, worst_aliased);
  INFO("raw " << worst_raw << ", box-corrected " << worst << ", alias-corrected " << worst_aliased);
  // The pixel box alone is worth up to 1 − sinc²(0.06π) = 1.2 % here: the comparison sees it.
  CHECK(worst_raw > 5e-3);
  // After the box, aliasing remains: the PSF's sharp in-focus core has a broad spectrum, and its
  // transform near f ± 1 (times the box's sidelobe sinc(0.94π) ≈ 0.06) is a few 1e-3 of Φ̂(f).
  CHECK(worst < 1e-2);
  // With the nearest aliases added, only the generator's discretisation is left (time steps of
  // 1 px rim motion, piecewise-constant annuli) and farther aliases: 1e-3.
  CHECK(worst_aliased < 1e-3);
}

TEST_CASE("Table 1 theory entries from the T -> infinity closed forms", "[otf][table1]") {
  // A = 100, w = 1, T = S = 1, |f| = 0.1, the paper's M for each bokeh.
  Figures disc = theory_figures("disc", 100, 1, 1, 1, 100 / std::sqrt(3.0), 0.1);
  Figures bowl = theory_figures("bowl", 100, 1, 1, 1, 100, 0.1);
  // The closed forms: 1/√3 and 2/3 for the disc, 3π²/32 and 1 for the bowl (exact to rounding, 1e-12).
  CHECK(disc.hf_percent() == Approx(100 / std::sqrt(3.0)).epsilon(1e-12));
  CHECK(disc.invariance_percent() == Approx(200.0 / 3).epsilon(1e-12));
  CHECK(bowl.hf_percent() == Approx(100 * 3 * kPiD * kPiD / 32).epsilon(1e-12));
  CHECK(bowl.invariance_percent() == Approx(100).epsilon(1e-12));
  // As printed in the paper (one decimal).
  CHECK(std::round(disc.hf_percent() * 10) / 10 == 57.7);
  CHECK(std::round(bowl.hf_percent() * 10) / 10 == 92.5);
  auto t = table1(100, 1, 1, 1, 0.1, {0.5, 0.75, 1.0});  // literals below rounded to 6 digits: 1e-5
  CHECK(t["disc"]["theory"]["invariance_percent"].get<double>() == Approx(66.6667).epsilon(1e-5));
  CHECK(t["bowl"]["theory"]["hf_preservation_percent"].get<double>() == Approx(92.5275).epsilon(1e-5));
  // With T = 1 the figures fall short toward the range edges (tail clipping).
  auto& m = t["bowl"]["measured"];
  CHECK(m[0]["hf_preservation_percent"].get<double>() > m[2]["hf_preservation_percent"].get<double>());
}

TEST_CASE("measured figures on the inner half approach theory as T grows", "[otf][table1]") {
  // S = Tw as in the paper; inner half |s| <= S/4, |m| <= M/4. Theory on that sub-range, from the
  // closed forms with the bound of the full range: bowl 92.5 % / 100 %, disc 79.4 % / 91.7 %.
  for (const char* name : {"bowl", "disc"}) {
    std::shared_ptr<const Bokeh> b = make_bokeh_from_spec(name);
    double M = std::string(name) == "disc" ? 100 / std::sqrt(3.0) : 100;
    double gap[2];
    int k = 0;
    for (double T : {2.0, 16.0}) {
      FocusSweepOtf otf(b, {100, 1, T, 0.1, 0, T / 4});
      Figures meas = measured_figures(otf, T, M, 0.5, 9, 17);
      Figures th = theory_figures(name, 100, 1, T, T, M, 0.1, 0.5);
      gap[k++] = std::abs(meas.hf_percent() - th.hf_percent()) + std::abs(meas.invariance_percent() - th.invariance_percent());
      std::printf("[table1] %s T=%g inner half: HF %.2f %% (theory %.2f), invariance %.2f %% (theory %.2f)\n", name, T,
                  meas.hf_percent(), th.hf_percent(), meas.invariance_percent(), th.invariance_percent());
      if (T == 16) {
        // Tail clipping at T = 16 costs about 1 point of HF and 2 of invariance for the bowl (it
        // shrinks like 1/T): 2.5 points each.
        CHECK(meas.hf_percent() == Approx(th.hf_percent()).margin(2.5));
        CHECK(meas.invariance_percent() == Approx(th.invariance_percent()).margin(2.5));
      }
    }
    CHECK(gap[1] < gap[0]);
  }
}

TEST_CASE("closed forms Eq. (6), (13) against the pixel PSF's transform, long exposure", "[otf][psf][heavy]") {
  // A = 40, w = 1, T = 16, |f| = 0.05 (32 oscillations of the bokeh transform over the sweep), an
  // interior point s = 1, m_par = 8 px/s. Grid: radius <= 0.5·40·(8 + 1) = 180 px, |m|T/2 = 64 px.
  const double A = 40, w = 1, T = 16, f = 0.05, s = 1, m = 8;
  for (const char* name : {"disc", "bowl"}) {
    std::shared_ptr<const Bokeh> b = make_bokeh_from_spec(name);
    auto img = render_psf(psf_params(name, A, w, T, s, {float(m), 0}, 2 * (180 + 64) + 9));
    double box = std::norm(sinc(kPiD * f));
    FocusSweepOtf otf(b, {A, w, T, f, 0, s});
    double scale = std::norm(otf.volume());  // to paper units
    double dft = std::norm(pixel_psf_transform(img, f, 0)) / box * scale;
    double cont = otf.mtf2_paper(s, m), closed = *mtf2_closed_form(name, A, w, f, m);
    std::printf("[otf] %s T=16 f=0.05: closed %.6g, continuous %.6g (%+.4f), pixel DFT/box %.6g (%+.4f)\n", name, closed,
                cont, cont / closed - 1, dft, dft / closed - 1);
    // The DFT adds the generator's discretisation and aliasing (~1e-3 here, see the low-frequency
    // test) to the finite exposure's own deviation from T → ∞, which `cont` measures.
    CHECK(std::abs(dft / closed - 1) < std::abs(cont / closed - 1) + 3e-3);
    // And the closed form holds to a few percent at this exposure (tails beyond ±T/2 are missing).
    CHECK(std::abs(dft / closed - 1) < 0.05);
  }
}

TEST_CASE("non-radial bokehs: pixel PSF transform agrees with the Fourier-slice OTF", "[otf][psf]") {
  // The two numeric paths for a bokeh without a radial CDF: the PSF generator point-samples the
  // density (8² per pixel), the OTF uses the Fourier slice of the density's projection. A 5-blade
  // iris at A = 40, T = 2, s = 0.3, m_par = 6 px/s, f = 0.03 along 0.3 rad. (The point reflection
  // beyond focus only flips the sign of the transform's imaginary part, which for a polygon centred
  // on its centroid starts at third order in q: too small to test at frequencies the pixel grid
  // resolves without aliasing.)
  auto b = std::shared_ptr<const Bokeh>(make_bokeh_from_spec("polygon:5"));
  const double f = 0.03, angle = 0.3, s = 0.3, m = 6;
  FocusSweepOtf otf(b, {40, 1, 2, f, angle, s});
  auto p = psf_params("polygon:5", 40, 1, 2, s, {float(m * std::cos(angle)), float(m * std::sin(angle))}, 81);
  p.supersample = 8;
  auto img = render_psf(p);
  double fx = f * std::cos(angle), fy = f * std::sin(angle);
  std::complex<double> dft = pixel_psf_transform(img, fx, fy) / (sinc(kPiD * fx) * sinc(kPiD * fy));
  std::complex<double> cont = otf.normalised(s, m);
  double rel = std::abs(dft - cont) / std::abs(cont);
  std::printf("[otf] polygon:5 f=0.03: |DFT/box - continuous| / |continuous| = %.5f\n", rel);
  // Complex values, not only magnitudes. Point sampling, the slice's 1024² grid and aliasing each
  // leave ~1e-3 (2.3e-3 measured): 5e-3.
  CHECK(rel < 5e-3);
  // The comparison resolves that level: a different PSF (the focus on the other side of the
  // exposure's centre) is much farther away.
  PsfParams mirrored = p;
  mirrored.s = -s;
  auto other = render_psf(mirrored);
  std::complex<double> dft_other = pixel_psf_transform(other, fx, fy) / (sinc(kPiD * fx) * sinc(kPiD * fy));
  CHECK(std::abs(dft_other - cont) > 4 * 5e-3 * std::abs(cont));
}

TEST_CASE("require_affordable refuses up front exactly what normalised_at would refuse part-way, in the same words", "[otf][input]") {
  // The hostile campaign's leftover: `sweep mtf --bokeh disc --f 0.5 --A 5500` passed the setup's
  // check (m_max = the sub-range's M/2) and failed seconds later on the speed-axis curves, which run
  // to 1.1·A|w|/2 = 3025 px/s. 4·T·(A|w|/2 + |m|)·|f| panels: 1.16e4 there, 9500 at |m| = 2000.
  std::shared_ptr<const Bokeh> disc = make_bokeh_from_spec("disc");
  FocusSweepOtf otf(disc, {5500, 1, 1, 0.5, 0, 0.5, 0.5, 100});
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  const std::string up_front = message([&] { otf.require_affordable(0.5, 3025); });
  CHECK(up_front.find("need 1.16e+04 quadrature panels per value (at most 10000)") != std::string::npos);
  CHECK(up_front == message([&] { (void)otf.normalised_at(0.5, 0, 3025); }));
  CHECK(message([&] { otf.require_affordable(0.5, 2000); }).empty());
  CHECK(message([&] { (void)otf.normalised_at(0.5, 0, 2000); }).empty());
  // The sign of f does not matter: |f| sets the oscillation.
  CHECK_FALSE(message([&] { otf.require_affordable(-0.5, 3025); }).empty());
  CHECK_FALSE(message([&] { (void)otf.normalised_at(-0.5, 0, 3025); }).empty());
}
