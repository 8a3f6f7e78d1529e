// A bokeh is the distribution of light over the lens aperture: the shape of a defocused point.
// One definition serves both the ray-traced cameras (which sample it) and the analytic PSF
// generator (which integrates it), so the two can never disagree about what "bowl" means.
//
// Coordinates are on the unit disc: the lens point is R·p for aperture radius R, |p| <= 1.
// density(p) is the normalised density of transmitted light over the disc (it integrates to 1);
// efficiency() is the transmitted fraction relative to the open disc (1 for disc and ideal bowl,
// η = α − α²/4 for the clipped bowl). A sample carries that efficiency as its weight, so an
// attenuating bokeh darkens the image exactly as the physical attenuator would.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "renderer/math.h"
#include "renderer/params.h"
#include "renderer/registry.h"

namespace sweep {

struct BokehSample {
  Vec2 p;             // point on the unit disc
  float weight = 1;   // throughput weight (= efficiency() for exact sampling)
};

class Bokeh {
 public:
  virtual ~Bokeh() = default;
  // Unique for the process's lifetime (never reused, unlike an address): a key for caches of
  // per-bokeh results (camera/lens_time_aim.cpp).
  uint64_t instance_id() const { return instance_id_; }
  virtual std::string name() const = 0;
  // Maps a uniform 2D sample to a point distributed with density(). Exact (inverse CDF) samplers.
  virtual BokehSample sample(Vec2 u) const = 0;
  // Normalised density over the unit disc (area measure); 0 outside it.
  virtual double density(Vec2 p) const = 0;
  virtual double efficiency() const = 0;
  // For radially symmetric bokehs: the fraction of the light within radius r of the centre
  // (0 at r = 0, 1 at r >= 1). The PSF generator uses it to integrate pixel areas exactly where the
  // density is singular (the bowl's rim).
  virtual bool radially_symmetric() const { return false; }
  virtual double radial_cdf(double r) const { return 0; }
  // Parameters as JSON, for headers and `sweep info`.
  virtual json describe() const { return {{"type", name()}}; }
  // Optionally, for radially symmetric bokehs: the density integrated along a chord, which lets the focus sweep sample lens and time
  // together along the lines that image to one point (camera/lens_time_aim.h). For the line at distance d (0 <= d < 1) from the centre, with x the
  // coordinate along it from the foot of the perpendicular, chord_integral(d, x) = ∫_0^x density
  // (odd in x, constant beyond the rim at |x| = √(1 − d²)); chord_inverse(d, v) is its inverse for
  // |v| up to the half-chord's mass. A bokeh without them is sampled as before.
  virtual bool has_chord() const { return false; }
  virtual double chord_integral(double d, double x) const { return 0; }
  virtual double chord_inverse(double d, double v) const { return 0; }

 private:
  static uint64_t next_instance_id();
  const uint64_t instance_id_ = next_instance_id();
};

using BokehRegistry = Registry<Bokeh, Params&>;

// Builds a bokeh from its scene-file object {"type": "disc" | "bowl" | ...}; checks unused keys.
std::unique_ptr<Bokeh> make_bokeh(Params& p);
// The CLI's compact spelling: "disc", "bowl", "clipped_bowl:0.5", "polygon:6", "image:FILE". The
// part after ':' is the bokeh's one main parameter, which the bokeh's own file declares with a
// BokehSpelling (so a new bokeh with a parameter is still one file).
std::unique_ptr<Bokeh> make_bokeh_from_spec(const std::string& spec);

enum class SpellingValue { Number, Integer, Text };
struct BokehSpelling {
  // "TYPE:VALUE" sets the scene-file key `key` of bokeh `type` to VALUE, parsed as `kind`.
  BokehSpelling(const std::string& type, const std::string& key, SpellingValue kind);
};

}  // namespace sweep
