// Aimed lens-and-time sampling for swept lenses (issue #17): the sampler behind CameraSample::aim.
//
// Why: a focus-sweep pixel integrates its scene point over pixel × lens × time, five dimensions,
// but for a point moving at constant image velocity on a plane of constant slope the image offset
// depends on the lens point p and the normalised time τ only through the 2D vector
// w = c·(p + μ), c = τ − τ_s (renderer/base/camera.h, LensTimeAim). Stratifying (p, τ) in 3D
// spends a third of the stratification along lines where the integrand is constant: measured
// N^-0.67. Drawing w from two stratified uniforms and (p, τ) along its line from the third makes
// the image two-dimensional again.
//
// How: w is drawn through the concentric map of the two uniforms (compact strata) from the density
// q(w) = arccos(ρ/R) / (2π R ρ), ρ = |w| (the marginal of w for the bowl with a centred sweep and
// no motion; tabulated, and the weight uses the table's own density), where R(ŵ) is how far the
// reachable offsets extend along ŵ; from |μ| = 1 on the angle is confined to the cones that hold
// them. Given w, the points (p, τ) with c·(p + μ) = w form the line
// v = p + μ = ŵ·ℓ, c = ρ/ℓ; with y = 1/c the lens-time density B(p)·dτ becomes B(ŵℓ − μ)·dℓ/ρ, so
// the line's mass is K(w) = (1/ρ)·∫ B along the bokeh's chord over the ℓ that give c in
// [−τ_s, 1 − τ_s] (the bokeh's chord_integral). The third uniform picks ℓ by inverting that
// integral, in the order of increasing τ. The joint density of (p, τ) drawn so is q(w)·B/K(w)
// per the lens-time measure, so the weight K(w)/q(w) makes every estimate unbiased for any aim;
// with the bowl, a centred sweep and no motion it is 1 up to the table's resolution.
#pragma once
#include <optional>

#include "renderer/base/bokeh.h"
#include "renderer/base/camera.h"

namespace sweep {

struct AimedLensTime {
  Vec2 p;          // lens point on the unit disc
  float time;      // normalised time in [0, 1)
  double weight;   // K(w)/q(w): multiplies the bokeh's efficiency; 0 where no lens-time point images to w
};

// `u_image`: the two uniforms that place the image offset w; `u_line`: the one that places the
// point along w's line. The bokeh must have chord integrals (Bokeh::has_chord()).
AimedLensTime sample_aimed_lens_time(const Bokeh& bokeh, const LensTimeAim& aim, Vec2 u_image, float u_line);

// E[weight²] of the aim's samples (1 when q is the exact marginal of w): the factor by which the
// weights alone raise the variance. From a 256-point (0, 2)-net of the image uniforms (the weight
// does not depend on the line's uniform); the last (bokeh, aim) asked for on each thread is
// remembered, as the pixels of one surface share their aim.
double aimed_weight_second_moment(const Bokeh& bokeh, const LensTimeAim& aim);

}  // namespace sweep
