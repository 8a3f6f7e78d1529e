// `sweep mtf`: squared MTFs of the focus-sweep PSF over a depth range |s| <= S/2 and motion range
// |m| <= M/2, and the paper's figures of merit, from the continuous finite-exposure OTF
// (camera/otf.h), optionally compared with the transform of generated pixel PSFs (--dft).
//   sweep mtf --bokeh bowl --A 100 --w 1 --T 1 --S 1 --M 100 --f 0.1 [--f-angle DEG] [--rho R]
//             [--dft] [--json] [-o out.json] [--csv out.csv] [--plot out.png]
//   sweep mtf --table1 [--json]          (disc with M = Aw/√3, bowl with M = Aw; rho 0.5, 0.75, 1)
// Output: figures of merit, "curves" (|OTF|² along the speed axis m·f/|f| at |f|, for s = 0, ρS/4,
// ρS/2) and "frequency_curves" (|OTF|² against |f| up to 0.5 cycles/px at three (s, m) points).
// Units: paper units (un-normalised kernel, see camera/otf.h); "over_bound" columns divide by
// 2A³T/(3SM|f|²).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "renderer/install_paths.h"
#include "renderer/base/bokeh.h"
#include "renderer/text_numbers.h"
#include "camera/focus_sweep_psf.h"
#include "camera/mtf_analysis.h"
#include "camera/mtf_figures.h"
#include "cli/command.h"
#include "renderer/error.h"
#include "renderer/image_io.h"
#include "renderer/process.h"

namespace sweep {
namespace {

struct Opts {
  std::string bokeh = "bowl", A = "100", w = "1", T = "1", S = "1", M, f = "0.1", angle = "0", rho = "1",
              n_s = "21", n_m = "41", out, csv, plot;
  bool table1 = false, json_out = false, dft = false;
};

void need(bool ok, const std::string& msg) {
  if (!ok) throw InputError(msg);
}

MtfSetup parse(const Opts& o) {
  MtfSetup s;
  s.bokeh = make_bokeh_from_spec(o.bokeh);
  s.A = parse_finite("--A", o.A);
  s.w = parse_finite("--w", o.w);
  s.T = parse_finite("--T", o.T);
  s.S = parse_finite("--S", o.S);
  s.f = parse_finite("--f", o.f);
  s.angle = parse_finite("--f-angle", o.angle) * kPiD / 180;
  s.rho = parse_finite("--rho", o.rho);
  s.n_s = parse_int("--n-s", o.n_s);
  s.n_m = parse_int("--n-m", o.n_m);
  s.M = o.M.empty() ? 0 : parse_finite("--M", o.M);
  if (!o.M.empty() && !(s.M > 0)) throw InputError("mtf: --M must be > 0");
  validate(s);
  return s;
}

// Runs scripts/plot_mtf.py (renderer/process.h: no shell) into a temporary PNG that is renamed only
// when the script succeeds. Its JSON input is a temporary too, never committed, given as its stdin:
// a signal or a failure removes both (a /tmp/sweep_mtf_PID.json used to survive SIGTERM).
void plot(const std::string& json_text, const std::string& png, bool is_table1) {
  std::string script = data_file("scripts/plot_mtf.py");
  AtomicOutput data(png + ".json");
  write_file_contents(data, json_text.data(), json_text.size(), png);
  AtomicOutput out(png);
  std::vector<std::string> args = {"/usr/bin/python3", script};
  if (is_table1) args.push_back("--table1");
  args.push_back("/dev/stdin");
  args.push_back("/dev/fd/3");  // the temporary itself, not its name (--plot is always a .png)
  std::string err;
  bool ok = run_process(args, "", out.fd(), &err, data.fd());
  if (!ok) {  // a full disk, typically: the traceback's last line says why
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    std::string why = err.substr(err.find_last_of('\n') + 1);
    throw InputError("--plot " + png + ": cannot draw the plot: " + (why.empty() ? "scripts/plot_mtf.py failed" : printable_line(why)));
  }
  out.commit();
}

CommandRegistration reg("mtf", "Focus-sweep squared MTFs and the paper's figures of merit (Table 1)", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_flag("--table1", o->table1, "Reproduce Table 1 (disc and bowl, rho = 0.5, 0.75, 1)");
  app.add_flag("--json", o->json_out, "Print JSON on stdout");
  app.add_flag("--dft", o->dft, "Also compare with the transform of generated pixel PSFs");
  app.add_option("--bokeh", o->bokeh, "disc | bowl | clipped_bowl[:ALPHA] | polygon:N | image:FILE");
  app.add_option("--A", o->A, "Bokeh diameter per unit slope (pixels)");
  app.add_option("--w", o->w, "Sweep speed (slope per second)");
  app.add_option("--T", o->T, "Exposure (seconds)");
  app.add_option("--S", o->S, "Depth range: |s| <= S/2");
  app.add_option("--M", o->M, "Motion range: |m| <= M/2 (default Aw/sqrt(3) for disc, Aw otherwise)")->type_name("NUMBER")->default_str("auto");
  app.add_option("--f", o->f, "Spatial frequency |f| (cycles per pixel)");
  app.add_option("--f-angle", o->angle, "Direction of f (degrees from +x)");
  app.add_option("--rho", o->rho, "Use the sub-range |s| <= rho*S/2, |m| <= rho*M/2");
  app.add_option("--n-s", o->n_s, "Depth samples for the figures of merit");
  app.add_option("--n-m", o->n_m, "Speed samples for the figures of merit");
  app.add_option("-o,--output", o->out, "Write the JSON here");
  app.add_option("--csv", o->csv, "Write CSV here");
  app.add_option("--plot", o->plot, "Draw a PNG here (calls /usr/bin/python3 scripts/plot_mtf.py)");
  return [o]() {
    require_output_file(o->out, "-o", {".json"});
    require_output_file(o->csv, "--csv", {".csv"});
    require_output_file(o->plot, "--plot", {".png"});
    std::string text, csv;
    if (o->table1) {
      double A = parse_finite("--A", o->A), w = parse_finite("--w", o->w), T = parse_finite("--T", o->T),
             S = parse_finite("--S", o->S), f = parse_finite("--f", o->f);
      need(A > 0 && T > 0 && S > 0 && f > 0 && w != 0, "mtf --table1: --A, --T, --S, --f must be > 0 and --w != 0");
      auto t = table1(A, w, T, S, f, {0.5, 0.75, 1.0});
      text = t.dump(2);
      csv = table1_csv(t);
      if (!o->json_out && o->out.empty()) {
        for (auto& [name, v] : t.items()) {
          std::printf("%-5s theory  HF %6.2f %%  invariance %6.2f %%\n", name.c_str(),
                      v["theory"]["hf_preservation_percent"].get<double>(), v["theory"]["invariance_percent"].get<double>());
          for (auto& m : v["measured"])
            std::printf("      rho %.2f HF %6.2f %%  invariance %6.2f %%\n", m["rho"].get<double>(),
                        m["hf_preservation_percent"].get<double>(), m["invariance_percent"].get<double>());
        }
      }
    } else {
      MtfSetup st = parse(*o);
      auto j = mtf_analysis(st, o->bokeh, o->dft, &csv);
      text = j.dump(2);
      if (!o->json_out && o->out.empty())
        std::printf("%s: HF preservation %.2f %% of the bound, invariance %.2f %%\n", o->bokeh.c_str(),
                    j["measured"]["hf_preservation_percent"].get<double>(), j["measured"]["invariance_percent"].get<double>());
    }
    if (!o->plot.empty()) plot(text, o->plot, o->table1);  // first: the step that can fail
    if (o->json_out) std::cout << text << std::endl;
    if (!o->out.empty()) write_text_file(o->out, text + "\n");
    if (!o->csv.empty()) write_text_file(o->csv, csv);
    return kExitOk;
  };
});

}  // namespace
}  // namespace sweep
