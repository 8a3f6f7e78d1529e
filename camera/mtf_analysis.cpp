#include "camera/mtf_analysis.h"

#include <cstdio>

#include "camera/focus_sweep_psf.h"
#include "camera/mtf_figures.h"
#include "renderer/error.h"

namespace sweep {
namespace {

void need(bool ok, const std::string& msg) {
  if (!ok) throw InputError(msg);
}

}  // namespace

void validate(MtfSetup& s) {
  need(s.A > 0 && s.T > 0 && s.S > 0 && s.f > 0, "mtf: --A, --T, --S and --f must be > 0");
  need(s.w != 0, "mtf: --w must not be 0");
  need(s.rho > 0 && s.rho <= 1, "mtf: --rho must be in (0, 1]");
  need(s.n_s >= 2 && s.n_m >= 2 && s.n_s <= 1001 && s.n_m <= 1001, "mtf: --n-s and --n-m must be in [2, 1001]");
  // Default motion range: the paper's choices (disc Aw/√3, bowl and others Aw).
  if (s.M == 0) s.M = s.bokeh->name() == "disc" ? s.A * std::abs(s.w) / std::sqrt(3.0) : s.A * std::abs(s.w);
  need(s.M > 0, "mtf: --M must be > 0");
}

// Pixel PSFs at a few interior (s, m) points, their transforms against the continuous OTF.
static nlohmann::json dft_comparison(const MtfSetup& st, const FocusSweepOtf& otf, const std::string& spec) {
  nlohmann::json out = nlohmann::json::array();
  double ex = std::cos(st.angle), ey = std::sin(st.angle);
  for (auto [fs, fm] : {std::pair{0.0, 0.0}, std::pair{0.25, 0.25}, std::pair{-0.25, -0.125}}) {
    double s = fs * st.S * st.rho, m = fm * st.M * st.rho;
    PsfParams p;
    p.bokeh = st.bokeh;
    p.bokeh_spec = spec;
    p.A = st.A; p.w = st.w; p.T = st.T; p.s = s;
    p.m = {float(m * ex), float(m * ey)};
    double extent = 0.5 * st.A * (std::abs(st.w) * st.T / 2 + std::abs(s)) + std::abs(m) * st.T / 2;
    p.width = p.height = int(std::min(2049.0, 2 * std::ceil(extent) + 9));  // in double: a huge A must not overflow
    Image img = render_psf(p);
    double fx = st.f * ex, fy = st.f * ey;
    double dft = std::norm(pixel_psf_transform(img, fx, fy));
    double box = std::norm(sinc(kPiD * fx) * sinc(kPiD * fy));
    double cont = std::norm(otf.normalised(s, m));
    out.push_back({{"s", s}, {"m_par", m}, {"size", p.width}, {"continuous_mtf2_normalised", cont},
                   {"dft_mtf2_normalised", dft}, {"relative_difference", dft / cont - 1},
                   {"pixel_box_mtf2", box}, {"relative_difference_after_box_correction", dft / (box * cont) - 1},
                   {"captured_fraction", img.metadata["sweep:psf.captured_fraction"]}});
  }
  return out;
}

nlohmann::json mtf_analysis(const MtfSetup& st, const std::string& spec, bool with_dft, std::string* csv) {
  OtfSetup os{st.A, st.w, st.T, st.f, st.angle, st.rho * st.S / 2, 0.5, st.rho * st.M / 2};
  FocusSweepOtf otf(st.bokeh, os);
  // The speed-axis curves below run out to the closed forms' cut-off, beyond the sub-range's m_max.
  const double speed_half = std::max(st.M / 2, 0.5 * st.A * std::abs(st.w)) * 1.1;
  otf.require_affordable(st.f, speed_half);
  Figures fig = measured_figures(otf, st.S, st.M, st.rho, st.n_s, st.n_m);
  nlohmann::json j = {{"bokeh", st.bokeh->describe()}, {"A", st.A}, {"w", st.w}, {"T", st.T}, {"S", st.S},
                      {"M", st.M}, {"f", st.f}, {"f_angle_deg", st.angle * 180 / kPiD}, {"rho", st.rho},
                      {"bound", fig.bound}, {"volume", otf.volume()}, {"bokeh_transform", otf.transform().method()},
                      {"units", "squared MTF of the un-normalised kernel (volume T*eta*pi*A^2/4), as the paper's Eq. 6/13; "
                                "over_bound divides by 2A^3T/(3SM|f|^2)"}};
  j["measured"] = {{"min_mtf2", fig.min_mtf2}, {"max_mtf2", fig.max_mtf2},
                   {"hf_preservation_percent", fig.hf_percent()}, {"invariance_percent", fig.invariance_percent()}};
  Figures th = theory_figures(st.bokeh->name(), st.A, st.w, st.T, st.S, st.M, st.f);
  if (th.max_mtf2 > 0) {
    j["theory"] = {{"hf_preservation_percent", th.hf_percent()}, {"invariance_percent", th.invariance_percent()}};
    Figures sub = theory_figures(st.bokeh->name(), st.A, st.w, st.T, st.S, st.M, st.f, st.rho);
    j["theory_on_subrange"] = {{"hf_preservation_percent", sub.hf_percent()}, {"invariance_percent", sub.invariance_percent()}};
  }
  // Curves along the speed axis for s = 0, S/4, S/2 (within the chosen sub-range).
  nlohmann::json curves = nlohmann::json::array();
  std::string rows = "s,m_par,mtf2,mtf2_over_bound,mtf2_closed_form\n";
  for (double fs : {0.0, 0.25, 0.5}) {
    double s = fs * st.S * st.rho;
    nlohmann::json c = {{"s", s}};
    std::vector<double> ms, v, cf;
    const int n = 201;
    for (int i = 0; i < n; ++i) {
      // The speed axis out to the closed forms' cut-off Aw/2 (beyond the range M/2 for the disc).
      double m = -speed_half + 2 * speed_half * i / (n - 1);
      double val = otf.mtf2_paper(s, m);
      auto closed = mtf2_closed_form(st.bokeh->name(), st.A, st.w, st.f, m);
      ms.push_back(m);
      v.push_back(val);
      if (closed) cf.push_back(*closed);
      char line[160];
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%s\n", s, m, val, val / fig.bound,
                    closed ? std::to_string(*closed).c_str() : "");
      rows += line;
    }
    c["m_par"] = ms;
    c["mtf2"] = v;
    if (!cf.empty()) c["mtf2_closed_form"] = cf;
    curves.push_back(c);
  }
  j["curves"] = curves;
  // Along the frequency axis (direction f-angle, up to Nyquist) at the centre, half-way and at the
  // corner of the chosen (s, m) range.
  nlohmann::json fcurves = nlohmann::json::array();
  for (double k : {0.0, 0.5, 1.0}) {
    double s = k * st.rho * st.S / 2, m = k * st.rho * st.M / 2;
    std::vector<double> fs, v;
    for (int i = 1; i <= 100; ++i) {
      double f = 0.5 * i / 100;
      fs.push_back(f);
      v.push_back(std::norm(otf.volume() * otf.normalised_at(f, s, m)));
    }
    fcurves.push_back({{"s", s}, {"m_par", m}, {"f", fs}, {"mtf2", v}});
  }
  j["frequency_curves"] = fcurves;
  if (with_dft) j["dft_comparison"] = dft_comparison(st, otf, spec);
  if (csv) *csv = rows;
  return j;
}

std::string table1_csv(const nlohmann::json& t) {
  std::string csv = "bokeh,rho,hf_preservation_percent,invariance_percent,theory_hf_preservation_percent,theory_invariance_percent\n";
  for (auto& [name, v] : t.items())
    for (auto& m : v["measured"])
      csv += name + "," + m["rho"].dump() + "," + m["hf_preservation_percent"].dump() + "," +
             m["invariance_percent"].dump() + "," + v["theory"]["hf_preservation_percent"].dump() + "," +
             v["theory"]["invariance_percent"].dump() + "\n";
  return csv;
}

}  // namespace sweep
