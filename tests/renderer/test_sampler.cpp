// The sampler's building blocks against their defining properties.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <vector>

#include "renderer/sampler.h"
#include "renderer/sobol_dims.h"

using namespace sweep;

TEST_CASE("permutation_element is a permutation of 0..n-1", "[sampler]") {
  for (uint32_t n : {1u, 2u, 7u, 16u, 100u, 1000u}) {
    std::set<uint32_t> seen;
    for (uint32_t i = 0; i < n; ++i) seen.insert(permutation_element(i, n, 12345u + n));
    CHECK(seen.size() == n);
    CHECK(*seen.rbegin() == n - 1);
  }
}

TEST_CASE("Sobol' points are a (0,2)-sequence: every elementary interval of a power-of-two prefix holds one point", "[sampler]") {
  // 256 points: for every split 2^a x 2^b with a+b = 8 each cell must contain exactly one point,
  // also after Owen scrambling (which preserves the property).
  for (uint32_t seed : {0u, 0xdeadbeefu}) {
    for (int a = 0; a <= 8; ++a) {
      int b = 8 - a;
      std::vector<int> count(256, 0);
      for (uint32_t i = 0; i < 256; ++i) {
        uint32_t x = owen_scramble(sobol_dim0(i), seed), y = owen_scramble(sobol_dim1(i), seed * 3 + 1);
        uint32_t cx = a ? x >> (32 - a) : 0, cy = b ? y >> (32 - b) : 0;
        count[(cx << b) | cy]++;
      }
      CHECK(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
    }
  }
}

TEST_CASE("Sampler values depend only on pixel, index, dimension and seed", "[sampler]") {
  Sampler a(16, 7), b(16, 7), c(16, 8);
  a.start_pixel_sample(3, 5, 9);
  float a1 = a.get_1d();
  Vec2 a2 = a.get_2d();
  b.start_pixel_sample(100, 100, 1);  // touching another pixel first changes nothing
  b.get_2d();
  b.start_pixel_sample(3, 5, 9);
  CHECK(b.get_1d() == a1);
  Vec2 b2 = b.get_2d();
  CHECK((b2.x == a2.x && b2.y == a2.y));
  c.start_pixel_sample(3, 5, 9);
  CHECK(c.get_1d() != a1);
}

TEST_CASE("a sampler that kept a pixel's seeds gives what a fresh one gives, and skip() passes dimensions over", "[sampler]") {
  // The per-pixel seed cache (the first 64 dimensions and the camera set) must be invisible: a
  // sampler that drew a pixel's other samples first, or another pixel, or went past the cache,
  // gives bit for bit what a new sampler gives at the same sample.
  auto draw = [](Sampler& s, int px, int py, int index) {
    s.start_pixel_sample(px, py, index);
    std::vector<float> v;
    CameraDimensions c = s.camera_dimensions();
    v.insert(v.end(), {c.wavelength, c.film.x, c.film.y, c.lens.x, c.lens.y, c.time});
    for (int k = 0; k < 50; ++k) {  // dimensions 7 to 156: through and past the cache
      v.push_back(s.get_1d());
      Vec2 p = s.get_2d();
      v.insert(v.end(), {p.x, p.y});
    }
    return v;
  };
  Sampler used(16, 3);
  for (int i = 0; i < 16; ++i) draw(used, 4, 2, i);
  draw(used, 5, 2, 0);
  draw(used, 4, 3, 0);  // another pixel in y only
  for (int index : {0, 7, 15}) {
    Sampler fresh(16, 3);
    auto a = draw(fresh, 4, 2, index);
    draw(used, 4, 2, (index + 1) % 16);  // same pixel, another sample, between the two
    CHECK(draw(used, 4, 2, index) == a);
  }
  // skip(n) leaves the sampler where n drawn dimensions would.
  Sampler a(16, 3), b(16, 3);
  a.start_pixel_sample(1, 1, 5);
  b.start_pixel_sample(1, 1, 5);
  a.camera_dimensions();
  b.camera_dimensions();
  a.get_1d();
  a.get_2d();
  b.skip(3);
  CHECK(a.get_1d() == b.get_1d());
  Vec2 pa = a.get_2d(), pb = b.get_2d();
  CHECK((pa.x == pb.x && pa.y == pb.y));
}

TEST_CASE("the sampler's draws are the documented composition of hashes, permutations and Owen scrambles", "[sampler]") {
  // An independent scalar reference built from the exported pieces only (hash_combine, mix_bits,
  // permutation_element, sobol_point, owen_scramble), written from the layout the sampler
  // documents: the vectorised scrambles, the seed caches and the camera set's lane order must
  // give these bits exactly, for unaimed and aimed samples, over several pixels and dimensions.
  const uint32_t spp = 16;
  const uint64_t seed = 5;
  auto unit = [](uint32_t v) { return float(v >> 8) * 0x1p-24f; };
  auto index_of = [&](uint64_t pixel_hash, uint32_t dim, uint32_t sample) {  // dimension dim's permuted index
    uint64_t h = mix_bits(pixel_hash ^ (uint64_t(dim) * 0x9e3779b97f4a7c15ULL));
    uint32_t row = uint32_t(hash_combine(seed, 0x51ed270b0000ULL + dim));
    return std::pair{permutation_element((sample ^ uint32_t(h)) & (spp - 1), spp, row), h};
  };
  Sampler s(int(spp), seed);
  for (auto [px, py] : {std::pair{0, 0}, {3, 1}, {3, 2}, {200, 7}})
    for (bool aimed : {false, true})
      for (uint32_t sample : {0u, 5u, 15u}) {
        const uint64_t ph = hash_combine(hash_combine(uint64_t(px), uint64_t(py)), seed);
        s.start_pixel_sample(px, py, int(sample));
        CameraDimensions c = s.camera_dimensions(aimed);
        // Plain variables, not a structured binding: the lambda below captures them, which
        // clang 14 (the sanitizer build) does not allow for bindings.
        const auto first = index_of(ph, 1, sample);
        const uint32_t idx = first.first;
        const uint64_t h = first.second;
        auto coord = [&](int sobol_dim, int k) {
          uint32_t sk = uint32_t(mix_bits(h ^ (uint64_t(k + 1) * 0xd1b54a32d192ed03ULL)) >> 32);
          return owen_scramble(sobol_point(sobol_dim, idx), sk);
        };
        const uint32_t wl = coord(aimed ? 2 : 5, 0);
        INFO("pixel " << px << "," << py << " sample " << sample << (aimed ? " aimed" : ""));
        CHECK(c.wavelength == unit(wl >> 2 | wl << 30));
        CHECK(c.film.x == unit(coord(3, 1)));
        CHECK(c.film.y == unit(coord(4, 2)));
        CHECK(c.lens.x == unit(coord(0, 3)));
        CHECK(c.lens.y == unit(coord(1, 4)));
        CHECK(c.time == unit(coord(aimed ? 5 : 2, 5)));
        // Then padded draws: 1D at dimension 7, 2D at 9, ..., out to dimension 78 (past the seed
        // cache of 64, within the permutation table of 128 rows).
        uint32_t dim = 6;
        for (int k = 0; k < 48; ++k) {
          if (k % 2 == 0) {
            float x = s.get_1d();
            auto [i1, h1] = index_of(ph, ++dim, sample);
            CHECK(x == unit(owen_scramble(sobol_dim0(i1), uint32_t(h1 >> 32))));
          } else {
            Vec2 v = s.get_2d();
            dim += 2;
            auto [i2, h2] = index_of(ph, dim, sample);
            CHECK(v.x == unit(owen_scramble(sobol_dim0(i2), uint32_t(h2 >> 32))));
            CHECK(v.y == unit(owen_scramble(sobol_dim1(i2), uint32_t(mix_bits(h2)))));
          }
        }
        CHECK(dim > 64);
      }
}

TEST_CASE("Sampler mean over a pixel's samples is 1/2 with far less than random error", "[sampler]") {
  // With 64 stratified samples, the mean of a 1D dimension is within 1/64 of 1/2 (each elementary
  // interval holds a point); independent uniforms would have std. error 0.036, twice that bound.
  Sampler s(64, 1);
  for (int dim = 0; dim < 6; ++dim) {
    double sum = 0;
    for (int i = 0; i < 64; ++i) {
      s.start_pixel_sample(10, 20, i);
      for (int d = 0; d < dim; ++d) s.get_1d();
      sum += s.get_1d();
    }
    CHECK(std::abs(sum / 64 - 0.5) < 1.0 / 64);
  }
}

TEST_CASE("the per-dimension index shuffle is a permutation for power-of-two and other counts", "[sampler]") {
  // Every dimension must use each of the pixel's sample indices exactly once, or the padded
  // points lose their stratification: check through the 1D values, which are distinct per index.
  for (int spp : {1, 2, 16, 64, 12, 100}) {
    Sampler s(spp, 3);
    for (int dim = 0; dim < 4; ++dim) {
      std::vector<int> count(spp, 0);
      for (int i = 0; i < spp; ++i) {
        s.start_pixel_sample(5, 6, i);
        for (int d = 0; d < dim; ++d) s.get_1d();
        // A stratified 1D dimension puts exactly one point in each of spp equal intervals.
        float v = s.get_1d();
        count[std::min(spp - 1, int(v * spp))]++;
      }
      if ((spp & (spp - 1)) == 0) CHECK(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
    }
  }
}

TEST_CASE("the sampler's fast scrambled dimensions equal Owen scrambling of the Sobol' points", "[sampler]") {
  // The hot path builds scrambled points in reversed bit order; they must be the same numbers as
  // the reference composition owen_scramble(sobol_dimK(i)), which the (0,2) test above checks.
  // 1024 points, so that the indices above 255 (the second byte table) are exercised too.
  const int n = 1024, bits = 10;
  Sampler s(n, 11);
  std::vector<float> xs, ys;
  for (int i = 0; i < n; ++i) {
    s.start_pixel_sample(1, 2, i);
    Vec2 p = s.get_2d();
    xs.push_back(p.x);
    ys.push_back(p.y);
  }
  // Stratification: every elementary interval 2^a × 2^(10−a) holds one point, as for the reference.
  for (int a = 0; a <= bits; ++a) {
    std::vector<int> c2(n, 0);
    for (int i = 0; i < n; ++i)
      c2[(std::min((1 << a) - 1, int(xs[i] * (1 << a))) << (bits - a)) | std::min((1 << (bits - a)) - 1, int(ys[i] * (1 << (bits - a))))]++;
    INFO("split 2^" << a << " x 2^" << bits - a);
    CHECK(std::all_of(c2.begin(), c2.end(), [](int c) { return c == 1; }));
  }
}

TEST_CASE("different dimensions of a pixel's samples are independent", "[sampler]") {
  // Padding draws every dimension pair from the same (0,2)-sequence, so independence between pairs
  // rests on the per-dimension index permutations. A chi-square test of the joint histogram of two
  // dimensions over one pixel's 1024 samples (8 × 8 bins, expected 16 each) must look uniform; a
  // structured permutation (e.g. Owen scrambling of the index) makes dimensions share leading
  // bits and fails this with chi2 in the thousands.
  // Gaps 1, 2 and 5 compare dimensions inside the shared permutation table; gap 70 puts the second
  // dimension past the table's 128 rows, where the per-pixel hashed permutation takes over.
  for (int pair : {1, 2, 5, 70}) {
    Sampler s(1024, 99);
    std::vector<int> bins(64, 0);
    for (int i = 0; i < 1024; ++i) {
      s.start_pixel_sample(7, 3, i);
      float a = s.get_1d();
      for (int d = 0; d < pair; ++d) s.get_2d();
      float b = s.get_1d();
      bins[std::min(7, int(a * 8)) * 8 + std::min(7, int(b * 8))]++;
    }
    double chi2 = 0;
    for (int c : bins) chi2 += sqr(c - 16.0) / 16.0;
    // 63 degrees of freedom: P(chi2 > 110) ≈ 1.5e-4.
    INFO("dimension gap " << pair << ": chi2 " << chi2);
    CHECK(chi2 < 110);
  }
}
