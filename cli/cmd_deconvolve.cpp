// `sweep deconvolve BLURRED --psf PSF.exr -o OUT.exr [--method wiener|rl] [--prior constant|powerlaw]
//  [--nsr K] [--noise-sigma S] [--gamma G] [--boundary periodic|pad|taper] [--iterations N]`
// Deconvolves every channel of BLURRED with one PSF (post/deconvolve.h). The header metadata of the
// input is kept and the parameters used, with the prior estimated per channel, are added to it.
//   --prior constant --nsr K --boundary periodic  computes exactly conj(H) Y / (|H|^2 + K);
//   --prior constant --noise-sigma S              K = S^2 / (var(Y) - S^2);
//   --prior powerlaw --noise-sigma S              K(f) = N S^2 |f|^gamma / c, with c and gamma fitted to
//                                                 the input (post/image_prior.h) unless --gamma fixes gamma.
#include <iostream>
#include <memory>

#include "cli/post_options.h"
#include "post/deconvolve.h"
#include "post/fft.h"
#include "post/psf.h"
#include "cli/command.h"
#include "renderer/error.h"

namespace sweep::post {
namespace {

struct Opts {
  std::string input, psf, output, method = "wiener", prior = "powerlaw", boundary = "taper";
  double nsr = 0, noise_sigma = 0, gamma = 2;
  int iterations = 30, threads = 0;
};

CommandRegistration reg("deconvolve", "Deconvolve an image with a PSF (Wiener or Richardson-Lucy)", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("blurred", o->input, "Blurred image (EXR or any format OIIO reads)")->required();
  app.add_option("--psf", o->psf, "PSF image: channel Y, unit sum, origin at (w/2, h/2)")->required();
  app.add_option("-o,--output", o->output, "Output EXR")->required();
  app.add_option("--method", o->method, "wiener | rl (Richardson-Lucy)")->capture_default_str();
  app.add_option("--prior", o->prior, "Wiener image prior: constant | powerlaw")->capture_default_str();
  auto* nsr = app.add_option("--nsr", o->nsr, "Constant prior: noise-to-signal power ratio K");
  auto* sigma = app.add_option("--noise-sigma", o->noise_sigma, "Std of the white noise in [0,1] units");
  auto* gamma = app.add_option("--gamma", o->gamma, "Power-law prior: fixed exponent")->default_str("fitted");
  app.add_option("--boundary", o->boundary, "periodic | pad | taper")->capture_default_str();
  app.add_option("--iterations", o->iterations, "Richardson-Lucy iterations")->capture_default_str();
  app.add_option("--threads", o->threads, "FFT threads (0: all cores)")->check(in_range(0, kMaxThreads));
  return [o, nsr, sigma, gamma]() {
    DeconvolveOptions d;
    if (o->method == "wiener") d.method = DeconvMethod::Wiener;
    else if (o->method == "rl") d.method = DeconvMethod::RichardsonLucy;
    else throw InputError("--method: unknown method \"" + o->method + "\" (wiener or rl)");
    if (o->prior == "constant") d.wiener.prior = PriorKind::Constant;
    else if (o->prior == "powerlaw") d.wiener.prior = PriorKind::PowerLaw;
    else throw InputError("--prior: unknown prior \"" + o->prior + "\" (constant or powerlaw)");
    d.boundary = parse_boundary(o->boundary, "--boundary");
    if (nsr->count()) d.wiener.nsr = require_finite_nonnegative(o->nsr, "--nsr");
    if (sigma->count()) d.wiener.noise_sigma = require_finite_nonnegative(o->noise_sigma, "--noise-sigma");
    if (gamma->count()) d.wiener.gamma = require_finite_positive(o->gamma, "--gamma");
    if (d.method == DeconvMethod::Wiener) {
      if (d.wiener.prior == PriorKind::Constant && !d.wiener.nsr && !d.wiener.noise_sigma)
        throw InputError("--prior constant needs --nsr K or --noise-sigma S");
      if (d.wiener.prior == PriorKind::PowerLaw && !d.wiener.noise_sigma)
        throw InputError("--prior powerlaw needs --noise-sigma S");
    }
    // Richardson-Lucy converges in tens to hundreds of iterations; each costs two FFTs of the
    // image, so 10^4 is already minutes at 1024² and 10^8 would never end.
    if (o->iterations < 1 || o->iterations > 10000)
      throw InputError("--iterations: expected a count in [1, 10000], got " + std::to_string(o->iterations));
    if (o->threads < 0) throw InputError("--threads: expected a count >= 0, got " + std::to_string(o->threads));
    d.rl_iterations = o->iterations;
    require_output_file(o->output, "--output", {".exr"});
    set_fft_threads(o->threads);
    Image blurred = read_input_image(o->input);
    Plane psf = read_psf(o->psf);
    Image out = deconvolve_image(blurred, psf, d);
    out.metadata["sweep:deconvolve.psf"] = o->psf;
    require_finite_result(out, o->output);
    write_exr(o->output, out);
    return kExitOk;
  };
});

}  // namespace
}  // namespace sweep::post
