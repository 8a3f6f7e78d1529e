// The low-discrepancy sampler: padded, Owen-scrambled Sobol' (0,2)-sequence points.
// Every dimension pair draws from the first two Sobol' dimensions under a random permutation of the
// sample index and its own nested uniform (Owen) scramble hashed from (pixel, dimension, seed).
// The permutation decorrelates the dimensions (without it every dimension would be a scramble of
// the same van der Corput point). For a power-of-two spp up to 65536 and the table's first
// dimensions (128, fewer above 8192 spp: the table holds 2^20 entries) it is a table lookup: one
// random permutation per dimension, drawn once per render from (dimension, seed), applied to the
// index XOR a per-pixel, per-dimension mask, so each pixel still pairs its dimensions its own way;
// otherwise Kensler's hashed permutation per (pixel, dimension).
// The camera's dimensions (wavelength, pixel filter, lens, time) are the exception to padding:
// camera_dimensions() draws them jointly from Sobol' dimensions 0..5 under one index permutation,
// each dimension Owen-scrambled with its own per-pixel seed, so a pixel's points stay a (t, m, 6)-net
// and the camera integral (pixel × lens × time) converges faster than plain Monte Carlo; padded
// 2D pairs would stratify lens and time only separately (issue #17, README "Convergence"). For an
// aimed pixel (CameraSample::aim) the time and wavelength swap Sobol' dimensions (sampler.cpp).
// A sample's values are a pure function of (pixel, sample index, dimension, seed, spp): the image
// does not depend on how pixels are shared out among threads, and no state crosses pixels.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "renderer/math.h"

namespace sweep {

uint64_t mix_bits(uint64_t v);
uint64_t hash_combine(uint64_t a, uint64_t b);
// Burley 2020, "Practical Hash-based Owen Scrambling": a nested uniform scramble of the bits of v.
uint32_t owen_scramble(uint32_t v, uint32_t seed);
// Kensler 2013: element i of a pseudo-random permutation of [0, n) chosen by `seed`.
uint32_t permutation_element(uint32_t i, uint32_t n, uint32_t seed);
// First two dimensions of the Sobol' sequence as 32-bit fixed point.
uint32_t sobol_dim0(uint32_t index);
uint32_t sobol_dim1(uint32_t index);

// One joint sample of the camera's dimensions, each uniform in [0, 1).
struct CameraDimensions {
  float wavelength;
  Vec2 film;  // pixel-filter offset
  Vec2 lens;
  float time;
};

class Sampler {
 public:
  // Builds the permutation table (up to 2 MB, a few ms): construct one per render and copy it to
  // the workers, which share the table.
  Sampler(int spp, uint64_t seed);
  void start_pixel_sample(int px, int py, int sample_index) {
    if (!hashed_ || px != hashed_px_ || py != hashed_py_) {  // a pixel's samples come in a row: hash it once
      pixel_hash_ = hash_combine(hash_combine(uint64_t(uint32_t(px)), uint64_t(uint32_t(py))), seed_);
      hashed_ = true;
      hashed_px_ = px;
      hashed_py_ = py;
      seeds_valid_ = 0;
      camera_seeds_valid_ = false;
    }
    index_ = uint32_t(sample_index) % spp_;  // once here, not in every dimension's shuffle
    dim_ = 0;
  }
  // The first draw of a sample (it takes the dimensions 1..6 that get_1d/get_2d would have).
  // `aimed`: the camera aims this pixel's lens and time samples (the layout then differs).
  CameraDimensions camera_dimensions(bool aimed = false);
  float get_1d();
  Vec2 get_2d();
  // Passes over the next `n` dimensions without computing them (a draw nobody reads): the
  // dimensions after them are the same as if they had been drawn.
  void skip(int n) { dim_ += uint32_t(n); }
  int samples_per_pixel() const { return int(spp_); }
  uint64_t seed() const { return seed_; }

 private:
  // Dimension dim_'s permutation of the sample index: from the table where it has the row.
  uint32_t shuffle(uint32_t seed) const {
    if (dim_ < table_rows_) return table_data_[size_t(dim_) * spp_ + ((index_ ^ seed) & (spp_ - 1))];
    return shuffle_computed(seed);
  }
  uint32_t shuffle_computed(uint32_t seed) const;
  // A dimension's seeds (index permutation, first and second coordinate's scramble) are functions
  // of the pixel and the dimension only: worked out at a pixel's first sample and kept for the
  // rest, for the first kSeedDims dimensions and the camera's set.
  struct DimSeeds {
    uint32_t shuffle, scramble0, scramble1;
  };
  static constexpr uint32_t kSeedDims = 64;
  const DimSeeds& seeds(uint32_t dim) {
    if (dim < kSeedDims && (seeds_valid_ >> dim & 1)) return seeds_[dim];
    return new_seeds(dim);
  }
  const DimSeeds& new_seeds(uint32_t dim);
  DimSeeds seeds_[kSeedDims]{};
  uint64_t seeds_valid_ = 0;  // bit d: seeds_[d] holds this pixel's
  uint32_t camera_seeds_[7]{};  // the camera set's permutation seed, then each dimension's scramble
  bool camera_seeds_valid_ = false;
  uint32_t spp_;
  bool pow2_;  // spp a power of two: the index permutation needs no cycle walk
  uint64_t seed_;
  // table_rows_ dimensions × spp entries, row d the permutation of dimension d; empty unless pow2_.
  std::shared_ptr<const std::vector<uint16_t>> table_;
  const uint16_t* table_data_ = nullptr;  // table_'s entries: one load on the hot path, not three
  uint32_t table_rows_ = 0;
  uint64_t pixel_hash_ = 0;
  bool hashed_ = false;  // pixel_hash_ is that of (hashed_px_, hashed_py_)
  int hashed_px_ = 0, hashed_py_ = 0;
  uint32_t index_ = 0, dim_ = 0;
};

// A small fast PRNG (PCG32) for places that need a stream rather than a point set: noise
// synthesis, tests, benchmark ray generation.
class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed = 0x853c49e6748fea9bULL, uint64_t stream = 0xda3e39cb94b95bdbULL) {
    state_ = 0;
    inc_ = (stream << 1u) | 1u;
    next_u32();
    state_ += seed;
    next_u32();
  }
  uint32_t next_u32() {
    uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
  }
  float next_float() { return std::min(float(next_u32()) * 0x1p-32f, kOneMinusEpsilon); }
  double next_double() { return std::min(double(next_u32()) * 0x1p-32, 1.0 - 1e-16); }

 private:
  uint64_t state_, inc_;
};

}  // namespace sweep
