// The focus-sweep OTF along one frequency vector f = |f|·(cos a, sin a) (cycles/pixel), for an
// object of slope s and velocity m, with the bokeh centre at +m·t (so the phase is e^{−2πi (m·f) t};
// the paper's −m·t convention conjugates it, the MTF is the same):
//   Φ̂(s, m) = (1/T) ∫_{−T/2}^{T/2} ψ̂_{ρ(t)}(f) e^{−2πi (m·f) t} dt,   ρ(t) = A(wt − s)/2 (signed:
// the bokeh is point-reflected on the far side of focus, x = (wt − s)u in the paper's Eq. 3).
// This is the transform of the unit-sum PSF file (Φ̂ = 1 at f = 0). Only m·f enters: a velocity of any
// direction is described by its component m_par = m·f/|f| along f.
//
// UNITS. The paper's MTF formulas (Eq. 6, 13) and the Table 1 bound 2A³T/(3SM|f|²) use the
// un-normalised kernel, whose volume is T·∫bokeh = T·η·πA²/4 (η the bokeh's efficiency, the open
// aperture of diameter A having area πA²/4). mtf2_paper() = |T·η·(πA²/4)·Φ̂|² is in those units, so
// figures of merit divided by the bound are the paper's percentages. An attenuating bokeh (clipped
// bowl) loses η² in these units, as it loses light in the camera.
#pragma once
#include <complex>
#include <memory>
#include <optional>

#include "camera/bokeh_transform.h"
#include "renderer/image_io.h"

namespace sweep {

struct OtfSetup {
  double A = 100, w = 1, T = 1;
  double f = 0.1;      // |f|, cycles per pixel
  double angle = 0;    // direction of f, radians from +x (x right, y down the rows)
  double s_max = 0.5;  // largest |s| that will be asked for (sizes the transform tables)
  double f_max = 0;    // largest |f| normalised_at() will be asked for (0: f)
  double m_max = 0;    // largest |m_par| that will be asked for (bounds the work up front)
};

class FocusSweepOtf {
 public:
  FocusSweepOtf(std::shared_ptr<const Bokeh> b, const OtfSetup& setup);
  std::complex<double> normalised(double s, double m_par) const { return normalised_at(setup_.f, s, m_par); }
  // At another |f| along the same direction (|f| <= max(f, f_max)).
  std::complex<double> normalised_at(double f, double s, double m_par) const;
  // Throws, up front, the one-line InputError normalised_at(f, ·, m_par) would throw part-way
  // through an analysis: for a caller whose |m_par| at some |f| goes beyond the setup's m_max.
  void require_affordable(double f, double m_par) const;
  double volume() const;  // T·η·πA²/4
  double mtf2_paper(double s, double m_par) const { return std::norm(volume() * normalised(s, m_par)); }
  const OtfSetup& setup() const { return setup_; }
  const Bokeh& bokeh() const { return *bokeh_; }
  const BokehTransform& transform() const { return transform_; }

 private:
  std::shared_ptr<const Bokeh> bokeh_;
  OtfSetup setup_;
  BokehTransform transform_;
};

// The paper's T → ∞ squared MTFs in paper units, inside |m_par| <= Aw/2 (0 outside): Eq. (6) for the
// disc, Eq. (13) for the bowl; nullopt for other bokehs.
std::optional<double> mtf2_closed_form(const std::string& bokeh, double A, double w, double f, double m_par);
// Table 1's bound on the worst-case squared MTF: 2A³T/(3·S·M·|f|²).
double hf_bound(double A, double T, double S, double M, double f);

// Transform of a pixel PSF (unit-sum image, origin pixel (W/2, H/2)) at the frequency vector
// (fx, fy) cycles/pixel: Σ φ(x) e^{−2πi f·x} over pixel centres. It equals the continuous Φ̂ times
// the pixel's box transform sinc(πfx)·sinc(πfy), plus aliases.
std::complex<double> pixel_psf_transform(const Image& psf, double fx, double fy);

}  // namespace sweep
