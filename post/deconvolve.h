// Deconvolution of whole images, every channel alike, behind one interface for all methods:
// the boundary treatment (post/boundary.h) wraps a periodic method (Wiener or Richardson-Lucy).
#pragma once
#include <nlohmann/json.hpp>

#include "post/boundary.h"
#include "post/plane.h"
#include "post/wiener.h"
#include "renderer/image_io.h"

namespace sweep::post {

enum class DeconvMethod { Wiener, RichardsonLucy };

struct DeconvolveOptions {
  DeconvMethod method = DeconvMethod::Wiener;
  Boundary boundary = Boundary::Periodic;
  WienerParams wiener;
  int rl_iterations = 30;
};

// One plane; `report` receives what the method estimated (e.g. the fitted prior).
Plane deconvolve_plane(const Plane& y, const Plane& psf, const DeconvolveOptions& opts, nlohmann::json* report = nullptr);

// Every channel of `img`; the header metadata is kept and the parameters used are added under
// "sweep:deconvolve.*".
Image deconvolve_image(const Image& img, const Plane& psf, const DeconvolveOptions& opts);

}  // namespace sweep::post
