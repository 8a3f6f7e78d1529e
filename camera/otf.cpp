#include "camera/otf.h"

#include <cmath>
#include <cstdio>

#include "renderer/error.h"

namespace sweep {
namespace {

constexpr double kGLx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                            0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double kGLw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                            0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

double max_radius(const OtfSetup& s) { return 0.5 * s.A * (std::abs(s.w) * s.T / 2 + s.s_max); }
double max_f(const OtfSetup& s) { return std::max(s.f, s.f_max); }

// Each value costs ~0.5 µs per panel and a figure of merit takes ~10³ values: beyond 10⁴ panels
// (A ≈ 5·10³ px for the default analysis, whose frequency curves reach |f| = 0.5) one `sweep mtf`
// would run for minutes to hours (the clipped bowl, 15 s at A = 19000). Refused with the number,
// before any quadrature.
void check_panels(const OtfSetup& p, double m_par, double panels) {
  constexpr double kMaxPanels = 1e4;
  if (!(panels > kMaxPanels)) return;
  char msg[320];
  std::snprintf(msg, sizeof msg,
                "focus-sweep OTF: A = %g, |w| = %g, T = %g, |f| = %g and |m| = %g need %.3g quadrature panels per "
                "value (at most %.0f): lower A, w, T, f or the motion range",
                p.A, std::abs(p.w), p.T, p.f, std::abs(m_par), panels, kMaxPanels);
  throw InputError(msg);
}

// The integrand of normalised_at() oscillates with period 2/(A|w||f|) in t through the bokeh
// transform and 1/|m_par f| through the phase: at most this many cycles per second.
double max_frequency(const OtfSetup& p, double f, double m_par) { return (0.5 * p.A * std::abs(p.w) + std::abs(m_par)) * std::abs(f); }

// normalised_at()'s panel count at (f, m_par): a quarter period each.
double panel_count(const OtfSetup& p, double f, double m_par) { return 4 * p.T * max_frequency(p, f, m_par); }

// The setup, once its largest case (|f| and |m_par| at their maxima) is known to be affordable:
// before the transform tables are sized from it.
const OtfSetup& checked(const OtfSetup& s) {
  OtfSetup at_max = s;
  at_max.f = max_f(s);
  check_panels(at_max, s.m_max, panel_count(s, at_max.f, s.m_max));
  return s;
}

}  // namespace

FocusSweepOtf::FocusSweepOtf(std::shared_ptr<const Bokeh> b, const OtfSetup& setup)
    : bokeh_(std::move(b)), setup_(checked(setup)), transform_(*bokeh_, setup.angle, max_radius(setup) * max_f(setup) + 0.1) {}

void FocusSweepOtf::require_affordable(double f, double m_par) const {
  OtfSetup p = setup_;
  p.f = f;
  check_panels(p, m_par, panel_count(p, f, m_par));
}

double FocusSweepOtf::volume() const { return setup_.T * bokeh_->efficiency() * kPiD * setup_.A * setup_.A / 4; }

std::complex<double> FocusSweepOtf::normalised_at(double f, double s, double m_par) const {
  OtfSetup p = setup_;
  p.f = f;
  double a = -p.T / 2, b = p.T / 2;
  // 8-point Gauss-Legendre panels of a quarter period keep the quadrature error far below 1e-9.
  // |wt − s| has a kink at t = s/w: a panel boundary.
  double freq = max_frequency(p, f, m_par);
  double panel = freq > 0 ? 0.25 / freq : p.T;
  check_panels(p, m_par, panel_count(p, f, m_par));
  std::vector<double> breaks{a};
  if (p.w != 0 && s / p.w > a && s / p.w < b) breaks.push_back(s / p.w);
  breaks.push_back(b);
  std::complex<double> sum = 0;
  for (size_t k = 0; k + 1 < breaks.size(); ++k) {
    double len = breaks[k + 1] - breaks[k];
    int n = std::max(1, int(std::ceil(len / panel)));
    double h = len / n;
    for (int i = 0; i < n; ++i)
      for (int g = 0; g < 8; ++g) {
        double t = breaks[k] + h * (i + 0.5 + 0.5 * kGLx[g]);
        double rho = 0.5 * p.A * (p.w * t - s);
        sum += 0.5 * h * kGLw[g] * transform_(rho * p.f) * std::polar(1.0, -2 * kPiD * m_par * p.f * t);
      }
  }
  return sum / p.T;
}

std::optional<double> mtf2_closed_form(const std::string& bokeh, double A, double w, double f, double m_par) {
  if (bokeh != "disc" && bokeh != "bowl") return std::nullopt;
  double edge = 0.5 * A * std::abs(w);
  if (std::abs(m_par) > edge) return 0.0;
  if (bokeh == "disc") return A * A / (w * w * f * f) * (1 - 4 * m_par * m_par / (A * A * w * w));
  if (bokeh == "bowl") return kPiD * kPiD * A * A / (16 * w * w * f * f);
  return std::nullopt;
}

double hf_bound(double A, double T, double S, double M, double f) { return 2 * A * A * A * T / (3 * S * M * f * f); }

std::complex<double> pixel_psf_transform(const Image& psf, double fx, double fy) {
  int ox = psf.width / 2, oy = psf.height / 2;
  std::complex<double> sum = 0;
  for (int j = 0; j < psf.height; ++j) {
    std::complex<double> row = 0;
    for (int i = 0; i < psf.width; ++i) {
      double v = psf.at(i, j, 0);
      if (v != 0) row += v * std::polar(1.0, -2 * kPiD * (fx * (i - ox)));
    }
    sum += row * std::polar(1.0, -2 * kPiD * (fy * (j - oy)));
  }
  return sum;
}

}  // namespace sweep
