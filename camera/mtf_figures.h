// The paper's two figures of merit (Sec. 3.2, Table 1) over |s| <= ρS/2 and |m| <= ρM/2:
// high-frequency preservation = min |OTF|² (paper units, see camera/otf.h), also as a percentage of
// the bound 2A³T/(3SM|f|²) with the full S and M; invariance = min/max |OTF|².
#pragma once
#include <nlohmann/json.hpp>

#include "camera/otf.h"

namespace sweep {

struct Figures {
  double min_mtf2 = 0, max_mtf2 = 0, bound = 0;
  double hf_percent() const { return 100 * min_mtf2 / bound; }
  double invariance_percent() const { return max_mtf2 > 0 ? 100 * min_mtf2 / max_mtf2 : 0; }
};

// From the continuous finite-T OTF on an n_s × n_m grid (endpoints included) of s and m_par.
Figures measured_figures(const FocusSweepOtf& otf, double S, double M, double rho, int n_s = 21, int n_m = 41);
// From the T → ∞ closed forms (disc, bowl), valid while S <= Tw; the min and max over
// |m_par| <= ρM/2 are at m_par = ±ρM/2 and 0 (the closed forms are even and monotone in |m_par|).
// The bound keeps the full S and M, as in measured_figures.
Figures theory_figures(const std::string& bokeh, double A, double w, double T, double S, double M, double f,
                       double rho = 1);

// Table 1: disc (M = Aw/√3) and bowl (M = Aw) at the given A, w, T, S, |f|, measured for each ρ.
nlohmann::json table1(double A, double w, double T, double S, double f, const std::vector<double>& rhos);

}  // namespace sweep
