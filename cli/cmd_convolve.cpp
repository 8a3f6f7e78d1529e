// `sweep convolve IMAGE --psf PSF.exr -o OUT.exr [--boundary periodic|pad]`
// Blurs every channel of IMAGE with the PSF: circularly (the synthetic blur that periodic
// deconvolution inverts exactly) or on a mirror-extended frame (no wrap-around at the edges).
#include <memory>

#include "cli/post_options.h"
#include "post/convolve.h"
#include "post/fft.h"
#include "post/psf.h"
#include "cli/command.h"
#include "renderer/error.h"

namespace sweep::post {
namespace {

struct Opts {
  std::string input, psf, output, boundary = "periodic";
  int threads = 0;
};

CommandRegistration reg("convolve", "Blur an image with a PSF (circular or padded)", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("image", o->input, "Image (EXR or any format OIIO reads)")->required();
  app.add_option("--psf", o->psf, "PSF image: channel Y, unit sum, origin at (w/2, h/2)")->required();
  app.add_option("-o,--output", o->output, "Output EXR")->required();
  app.add_option("--boundary", o->boundary, "periodic | pad")->capture_default_str();
  app.add_option("--threads", o->threads, "FFT threads (0: all cores)")->check(in_range(0, kMaxThreads));
  return [o]() {
    Boundary b = parse_boundary(o->boundary, "--boundary");
    if (b == Boundary::Taper) throw InputError("--boundary: taper is a deconvolution boundary; use periodic or pad");
    if (o->threads < 0) throw InputError("--threads: expected a count >= 0, got " + std::to_string(o->threads));
    require_output_file(o->output, "--output", {".exr"});
    set_fft_threads(o->threads);
    Image img = read_input_image(o->input);
    Plane psf = read_psf(o->psf);
    for (int c = 0; c < img.nchannels(); ++c)
      img.set_plane(c, convolve_plane(Plane(img.width, img.height, img.plane(c)), psf, b).px);
    img.metadata["sweep:convolve.psf"] = o->psf;
    img.metadata["sweep:convolve.boundary"] = boundary_name(b);
    require_finite_result(img, o->output);
    write_exr(o->output, img);
    return kExitOk;
  };
});

}  // namespace
}  // namespace sweep::post
