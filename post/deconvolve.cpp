#include "post/deconvolve.h"

#include "post/psf.h"
#include "post/richardson_lucy.h"

namespace sweep::post {

static Plane deconvolve_periodic(const Plane& y, const Spectrum& otf, const DeconvolveOptions& opts, nlohmann::json* report) {
  if (opts.method == DeconvMethod::RichardsonLucy) return richardson_lucy_periodic(y, otf, opts.rl_iterations);
  return wiener_deconvolve_periodic(y, otf, opts.wiener, report);
}

Plane deconvolve_plane(const Plane& y, const Plane& psf, const DeconvolveOptions& opts, nlohmann::json* report) {
  if (opts.boundary == Boundary::Periodic)
    return deconvolve_periodic(y, optical_transfer_function(psf, y.width, y.height), opts, report);
  int ew, eh;
  Frame f = extended_frame(y.width, y.height, psf.width, psf.height, opts.boundary, &ew, &eh);
  Spectrum otf = optical_transfer_function(psf, ew, eh);
  Plane e = reflect_extend(y, f, ew, eh);
  if (opts.boundary == Boundary::Taper) e = taper_margins(e, f, otf);
  return crop(deconvolve_periodic(e, otf, opts, report), f);
}

Image deconvolve_image(const Image& img, const Plane& psf, const DeconvolveOptions& opts) {
  Image out = img;
  nlohmann::json per_channel = nlohmann::json::object();
  for (int c = 0; c < img.nchannels(); ++c) {
    nlohmann::json report;
    Plane p(img.width, img.height, img.plane(c));
    out.set_plane(c, deconvolve_plane(p, psf, opts, &report).px);
    if (!report.is_null()) per_channel[img.channels[c]] = report;
  }
  auto& md = out.metadata;
  const bool wiener = opts.method == DeconvMethod::Wiener;
  md["sweep:deconvolve.method"] = wiener ? "wiener" : "rl";
  md["sweep:deconvolve.boundary"] = boundary_name(opts.boundary);
  md["sweep:deconvolve.psf_size"] = std::to_string(psf.width) + "x" + std::to_string(psf.height);
  if (wiener) {
    md["sweep:deconvolve.prior"] = opts.wiener.prior == PriorKind::Constant ? "constant" : "powerlaw";
    if (opts.wiener.nsr) md["sweep:deconvolve.nsr"] = *opts.wiener.nsr;
    if (opts.wiener.noise_sigma) md["sweep:deconvolve.noise_sigma"] = *opts.wiener.noise_sigma;
    if (opts.wiener.gamma) md["sweep:deconvolve.gamma"] = *opts.wiener.gamma;
    md["sweep:deconvolve.estimates"] = per_channel.dump();  // per channel: the prior actually used
  } else {
    md["sweep:deconvolve.iterations"] = opts.rl_iterations;
  }
  return out;
}

}  // namespace sweep::post
