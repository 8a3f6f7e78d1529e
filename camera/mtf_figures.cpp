#include "camera/mtf_figures.h"

#include <cmath>

#include <tbb/parallel_for.h>

#include "renderer/base/bokeh.h"

namespace sweep {

Figures measured_figures(const FocusSweepOtf& otf, double S, double M, double rho, int n_s, int n_m) {
  const auto& p = otf.setup();
  std::vector<double> v(size_t(n_s) * n_m);
  tbb::parallel_for(0, n_s, [&](int i) {
    double s = n_s > 1 ? rho * S / 2 * (-1 + 2.0 * i / (n_s - 1)) : 0;
    for (int j = 0; j < n_m; ++j) {
      double m = n_m > 1 ? rho * M / 2 * (-1 + 2.0 * j / (n_m - 1)) : 0;
      v[size_t(i) * n_m + j] = otf.mtf2_paper(s, m);
    }
  });
  Figures f;
  f.min_mtf2 = *std::min_element(v.begin(), v.end());
  f.max_mtf2 = *std::max_element(v.begin(), v.end());
  f.bound = hf_bound(p.A, p.T, S, M, p.f);
  return f;
}

Figures theory_figures(const std::string& bokeh, double A, double w, double T, double S, double M, double f,
                       double rho) {
  Figures r;
  r.bound = hf_bound(A, T, S, M, f);
  auto edge = mtf2_closed_form(bokeh, A, w, f, rho * M / 2), centre = mtf2_closed_form(bokeh, A, w, f, 0);
  if (!edge || !centre) return r;
  bool depth_covered = rho * S <= T * std::abs(w) * (1 + 1e-12);
  r.min_mtf2 = depth_covered ? std::min(*edge, *centre) : 0.0;
  r.max_mtf2 = std::max(*edge, *centre);
  return r;
}

nlohmann::json table1(double A, double w, double T, double S, double f, const std::vector<double>& rhos) {
  nlohmann::json out = nlohmann::json::object();
  for (std::string name : {"disc", "bowl"}) {
    double M = name == "disc" ? A * w / std::sqrt(3.0) : A * w;
    std::shared_ptr<const Bokeh> b = make_bokeh_from_spec(name);
    OtfSetup setup{A, w, T, f, 0, S / 2, 0, M / 2};
    FocusSweepOtf otf(b, setup);
    Figures th = theory_figures(name, A, w, T, S, M, f);
    nlohmann::json measured = nlohmann::json::array();
    for (double rho : rhos) {
      Figures m = measured_figures(otf, S, M, rho);
      Figures sub = theory_figures(name, A, w, T, S, M, f, rho);
      measured.push_back({{"rho", rho},
                          {"theory_on_subrange", {{"hf_preservation_percent", sub.hf_percent()},
                                                  {"invariance_percent", sub.invariance_percent()}}},
                          {"hf_preservation_percent", m.hf_percent()},
                          {"invariance_percent", m.invariance_percent()},
                          {"min_mtf2", m.min_mtf2},
                          {"max_mtf2", m.max_mtf2}});
    }
    out[name] = {{"A", A}, {"w", w}, {"T", T}, {"S", S}, {"M", M}, {"f", f}, {"bound", th.bound},
                 {"theory", {{"hf_preservation_percent", th.hf_percent()}, {"invariance_percent", th.invariance_percent()}}},
                 {"measured", measured},
                 {"units", "squared MTF of the un-normalised kernel (volume T*pi*A^2/4), as the paper's Eq. 6/13 and bound"}};
  }
  return out;
}

}  // namespace sweep
