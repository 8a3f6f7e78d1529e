#include "post/deconvolve.h"

#include <tbb/parallel_for.h>

#include "post/psf.h"
#include "post/richardson_lucy.h"

namespace sweep::post {
namespace {

// What every channel of one image shares: the extended grid and the OTF on it.
struct Setup {
  Frame frame;
  int ext_w = 0, ext_h = 0;
  Spectrum otf;
};

Setup prepare(const Plane& psf, int width, int height, Boundary boundary) {
  Setup s;
  if (boundary == Boundary::Periodic) {
    s.frame = Frame{0, 0, width, height};
    s.ext_w = width;
    s.ext_h = height;
  } else {
    s.frame = extended_frame(width, height, psf.width, psf.height, boundary, &s.ext_w, &s.ext_h);
  }
  s.otf = optical_transfer_function(psf, s.ext_w, s.ext_h);
  return s;
}

Plane deconvolve_prepared(const Plane& y, const Setup& s, const DeconvolveOptions& opts, nlohmann::json* report) {
  Plane e = y;
  if (opts.boundary != Boundary::Periodic) {
    e = reflect_extend(y, s.frame, s.ext_w, s.ext_h);
    if (opts.boundary == Boundary::Taper) e = taper_margins(e, s.frame, s.otf);
  }
  Plane x = opts.method == DeconvMethod::RichardsonLucy ? richardson_lucy_periodic(e, s.otf, opts.rl_iterations)
                                                        : wiener_deconvolve_periodic(e, s.otf, opts.wiener, report);
  return opts.boundary == Boundary::Periodic ? x : crop(x, s.frame);
}

}  // namespace

Plane deconvolve_plane(const Plane& y, const Plane& psf, const DeconvolveOptions& opts, nlohmann::json* report) {
  return deconvolve_prepared(y, prepare(psf, y.width, y.height, opts.boundary), opts, report);
}

Image deconvolve_image(const Image& img, const Plane& psf, const DeconvolveOptions& opts) {
  Image out = img;
  const Setup setup = prepare(psf, img.width, img.height, opts.boundary);
  std::vector<nlohmann::json> reports(img.nchannels());
  std::vector<Plane> results(img.nchannels());
  // Channels are independent; each FFT is itself multi-threaded, and oneTBB and FFTW's threads
  // share the cores between them.
  tbb::parallel_for(0, img.nchannels(), [&](int c) {
    results[c] = deconvolve_prepared(Plane(img.width, img.height, img.plane(c)), setup, opts, &reports[c]);
  });
  nlohmann::json per_channel = nlohmann::json::object();
  for (int c = 0; c < img.nchannels(); ++c) {
    out.set_plane(c, results[c].px);
    if (!reports[c].is_null()) per_channel[img.channels[c]] = reports[c];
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
