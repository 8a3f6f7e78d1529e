#include "renderer/sampler.h"

#include <immintrin.h>

#include "renderer/sobol_dims.h"

namespace sweep {

uint64_t mix_bits(uint64_t v) {
  // splitmix64 finaliser.
  v ^= v >> 31;
  v *= 0x7fb5d329728ea185ULL;
  v ^= v >> 27;
  v *= 0x81dadef4bc2dd44dULL;
  v ^= v >> 33;
  return v;
}

uint64_t hash_combine(uint64_t a, uint64_t b) { return mix_bits(a ^ (mix_bits(b) + 0x9e3779b97f4a7c15ULL + (a << 6) + (a >> 2))); }

static uint32_t reverse_bits(uint32_t v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0F0F0F0Fu) | ((v & 0x0F0F0F0Fu) << 4);
  return __builtin_bswap32(v);  // the byte and half-word swaps in one instruction
}

// A Laine-Karras style hash of bit-reversed values: each bit is changed by a function of the bits
// below it only, which on the reversed value is a nested uniform (Owen) scramble.
static uint32_t laine_karras(uint32_t v, uint32_t seed) {
  v ^= v * 0x3d20adeau;
  v += seed;
  v *= (seed >> 16) | 1u;
  v ^= v * 0x05526c56u;
  v ^= v * 0x53a22864u;
  return v;
}

uint32_t owen_scramble(uint32_t v, uint32_t seed) { return reverse_bits(laine_karras(reverse_bits(v), seed)); }

// Owen-scrambled first Sobol' dimension: the van der Corput point is the reversed index, and the
// scramble's own reversal cancels it.
static uint32_t scrambled_dim0(uint32_t index, uint32_t seed) { return reverse_bits(laine_karras(index, seed)); }

// Owen-scrambled second dimension, built directly in reversed bit order (the reversed direction
// numbers obey v' ← v' ^ (v' << 1) from v' = 1), so only the final reversal remains.
// The map index → reversed point is linear over GF(2), so it is the XOR of one table entry per
// index byte; a bit-by-bit loop branches on random index bits, which mispredicts half the time.
struct Dim1ByteTables {
  uint32_t t[4][256];
  Dim1ByteTables() {
    uint32_t v[32];
    v[0] = 1;
    for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] << 1);
    for (int b = 0; b < 4; ++b)
      for (uint32_t x = 0; x < 256; ++x) {
        uint32_t r = 0;
        for (int k = 0; k < 8; ++k)
          if (x >> k & 1) r ^= v[8 * b + k];
        t[b][x] = r;
      }
  }
};
static const Dim1ByteTables kDim1;

// reverse_bits(laine_karras(v, seed)) in four lanes at once (SSE4.1 multiplies, SSSE3 byte
// shuffles for the reversal: each byte's bits through a nibble table, then the bytes of each lane
// in reverse order). The same bits as the scalar form; a camera sample's six coordinates and a
// 2D draw's two take one pass instead of one 20-instruction reversal each.
static inline __m128i scramble_reverse4(__m128i v, __m128i seed) {
  v = _mm_xor_si128(v, _mm_mullo_epi32(v, _mm_set1_epi32(0x3d20adea)));
  v = _mm_add_epi32(v, seed);
  v = _mm_mullo_epi32(v, _mm_or_si128(_mm_srli_epi32(seed, 16), _mm_set1_epi32(1)));
  v = _mm_xor_si128(v, _mm_mullo_epi32(v, _mm_set1_epi32(0x05526c56)));
  v = _mm_xor_si128(v, _mm_mullo_epi32(v, _mm_set1_epi32(0x53a22864)));
  const __m128i rev_nibble = _mm_setr_epi8(0, 8, 4, 12, 2, 10, 6, 14, 1, 9, 5, 13, 3, 11, 7, 15);
  const __m128i low = _mm_set1_epi8(0x0F);
  const __m128i lo = _mm_and_si128(v, low), hi = _mm_and_si128(_mm_srli_epi16(v, 4), low);
  const __m128i bytes = _mm_or_si128(_mm_slli_epi16(_mm_shuffle_epi8(rev_nibble, lo), 4), _mm_shuffle_epi8(rev_nibble, hi));
  return _mm_shuffle_epi8(bytes, _mm_setr_epi8(3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12));
}

// to_unit_float of each lane (exact: the 24-bit integers convert without rounding).
static inline __m128 to_unit_float4(__m128i v) { return _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(v, 8)), _mm_set1_ps(0x1p-24f)); }

static uint32_t dim1_reversed(uint32_t index) {
  uint32_t r = kDim1.t[0][index & 0xFF];
  if (index > 0xFF)  // rare: more than 256 samples a pixel
    r ^= kDim1.t[1][index >> 8 & 0xFF] ^ kDim1.t[2][index >> 16 & 0xFF] ^ kDim1.t[3][index >> 24];
  return r;
}

// One round of Kensler's hash on the bits under `w` (a mask 2^k − 1 ≥ l − 1): a bijection of [0, 2^k).
static inline uint32_t kensler_round(uint32_t i, uint32_t w, uint32_t p) {
  i ^= p;
  i *= 0xe170893du;
  i ^= p >> 16;
  i ^= (i & w) >> 4;
  i ^= p >> 8;
  i *= 0x0929eb3fu;
  i ^= p >> 23;
  i ^= (i & w) >> 1;
  i *= 1u | p >> 27;
  i *= 0x6935fa69u;
  i ^= (i & w) >> 11;
  i *= 0x74dcb303u;
  i ^= (i & w) >> 2;
  i *= 0x9e501cc3u;
  i ^= (i & w) >> 2;
  i *= 0xc860a3dfu;
  i &= w;
  i ^= i >> 5;
  return i;
}

static inline uint32_t mask_above(uint32_t l) {
  uint32_t w = l - 1;
  w |= w >> 1;
  w |= w >> 2;
  w |= w >> 4;
  w |= w >> 8;
  w |= w >> 16;
  return w;
}

uint32_t permutation_element(uint32_t i, uint32_t l, uint32_t p) {
  const uint32_t w = mask_above(l);
  do i = kensler_round(i, w, p);
  while (i >= l);  // cycle-walk back into [0, l)
  return (i + p) % l;
}

// The same permutation for l = w + 1 a power of two: no cycle walk and no division.
static inline uint32_t permutation_element_pow2(uint32_t i, uint32_t w, uint32_t p) { return (kensler_round(i, w, p) + p) & w; }

uint32_t sobol_dim0(uint32_t index) { return reverse_bits(index); }

uint32_t sobol_dim1(uint32_t index) {
  // Generator matrix of the second Sobol' dimension: direction numbers v_{k+1} = v_k ^ (v_k >> 1).
  uint32_t r = 0;
  for (uint32_t v = 1u << 31; index; index >>= 1, v ^= v >> 1)
    if (index & 1) r ^= v;
  return r;
}

// The leading 24 bits, exactly: rounding to the nearest float could carry a point across the edge
// of an elementary interval (one point in ~10^4 at 4096 spp, which the net test caught), and the
// result is always below 1.
static float to_unit_float(uint32_t v) { return float(v >> 8) * 0x1p-24f; }

// The sample index is permuted per dimension by Kensler's hash (from a table or directly). It must
// be unrelated to the scrambles: a permutation from the nested-scramble family (e.g. Owen
// scrambling of the index bits) makes every dimension a scramble of the same van der Corput point,
// and then dimensions share their leading bits, which a test catches (tests/renderer/
// test_sampler.cpp) and which visibly biased the rendered PSFs.
Sampler::Sampler(int spp, uint64_t seed) : spp_(uint32_t(spp)), pow2_((spp_ & (spp_ - 1)) == 0), seed_(seed) {
  // Dimension d's permutation is row d: at most 2^20 entries in all (2 MB), and 128 rows cover
  // the dimensions of a depth-20 path. Rows are drawn from (d, seed) only, so every pixel shares
  // them; the per-pixel mask in shuffle() makes the pairing between dimensions differ by pixel.
  if (!pow2_ || spp_ > 65536) return;
  table_rows_ = std::min<uint32_t>(128, (1u << 20) / spp_);
  auto t = std::make_shared<std::vector<uint16_t>>(size_t(table_rows_) * spp_);
  for (uint32_t d = 0; d < table_rows_; ++d) {
    uint32_t p = uint32_t(hash_combine(seed_, 0x51ed270b0000ULL + d));
    for (uint32_t i = 0; i < spp_; ++i) (*t)[size_t(d) * spp_ + i] = uint16_t(permutation_element_pow2(i, spp_ - 1, p));
  }
  table_data_ = t->data();
  table_ = std::move(t);
}

uint32_t Sampler::shuffle_computed(uint32_t seed) const {
  return pow2_ ? permutation_element_pow2(index_, spp_ - 1, seed) : permutation_element(index_, spp_, seed);
}

const Sampler::DimSeeds& Sampler::new_seeds(uint32_t dim) {
  // One mix per dimension: pixel_hash_ is already a full hash of (pixel, seed).
  const uint64_t h = mix_bits(pixel_hash_ ^ (uint64_t(dim) * 0x9e3779b97f4a7c15ULL));
  const DimSeeds s{uint32_t(h), uint32_t(h >> 32), uint32_t(mix_bits(h))};
  if (dim >= kSeedDims) {  // deep paths: not kept (seeds_[0], never a draw's, is the scratch slot)
    seeds_[0] = s;
    return seeds_[0];
  }
  seeds_[dim] = s;
  seeds_valid_ |= uint64_t(1) << dim;
  return seeds_[dim];
}

float Sampler::get_1d() {
  const DimSeeds& s = seeds(++dim_);
  uint32_t idx = shuffle(s.shuffle);
  return to_unit_float(scrambled_dim0(idx, s.scramble0));
}

Vec2 Sampler::get_2d() {
  dim_ += 2;
  const DimSeeds& s = seeds(dim_);
  uint32_t idx = shuffle(s.shuffle);
  const __m128i v = _mm_setr_epi32(int(idx), int(dim1_reversed(idx)), 0, 0);
  const __m128i seed = _mm_setr_epi32(int(s.scramble0), int(s.scramble1), 0, 0);
  alignas(16) float f[4];
  _mm_store_ps(f, to_unit_float4(scramble_reverse4(v, seed)));
  return {f[0], f[1]};
}

// Which Sobol' dimension feeds which camera dimension. The lens pair takes (0, 1), a
// (0,2)-sequence, and time dimension 2, so lens × time — the focus sweep's blur, which dominates
// the noise — is a (1, m, 3)-net; the pixel filter takes (3, 4) and the wavelength 5 (6D: t ≤ 8,
// measured 5 at 4096 points). Measured on the unlit textured plane (96² crop, 1024 spp, before
// the wavelength rotation below): four other orders gave −2 % to +8 % noise, padding the
// wavelength +11 %, padding every camera dimension (the old sampler's scheme) +104 %.
CameraDimensions Sampler::camera_dimensions(bool aimed) {
  // One index permutation (table row 1) for the whole set, so the pixel's points stay a net; the
  // set as a whole is paired with the padded dimensions at random, like any padded pair.
  dim_ = 1;
  if (!camera_seeds_valid_) {
    const uint64_t h = mix_bits(pixel_hash_ ^ 0x9e3779b97f4a7c15ULL);
    camera_seeds_[0] = uint32_t(h);
    // Each dimension's own nested scramble, seeded per pixel: the net property survives it.
    for (int k = 0; k < 6; ++k) camera_seeds_[k + 1] = uint32_t(mix_bits(h ^ (uint64_t(k + 1) * 0xd1b54a32d192ed03ULL)) >> 32);
    camera_seeds_valid_ = true;
  }
  uint32_t point[kSobolDims];
  sobol_reversed_all(shuffle(camera_seeds_[0]), point);

  // The four hero wavelengths sit at u + i/4 (mod 1), so their set depends on frac(4u) only and
  // the hero's quarter on ⌊4u⌋. Rotating the bits two places right hands the set the coordinate's
  // leading (best stratified) bits and the hero's quarter its last two (fully scrambled, so still
  // uniform and independent): the spectral weight, which multiplies everything, is then
  // stratified over one period instead of four (5 % less noise on the textured plane at 1024 spp).
  // An aimed sample (camera/lens_time_aim.h) spends its time coordinate along a line whose image
  // barely changes: it takes the last Sobol' dimension and the wavelength takes dimension 2, so
  // lens × wavelength is the (1, m, 3)-net. Measured on the textured plane (96² crop, bowl,
  // 1024 spp): noise 1.32e-3 → 1.06e-3, blue 1.91e-3 → 1.34e-3; the two other orders of the
  // pixel filter, wavelength and line tried were within 1 % of this one.
  const int wl_dim = aimed ? 2 : 5, t_dim = aimed ? 5 : 2;
  // Coordinate k (wavelength, film x, film y, lens x, lens y, time) takes its Sobol' dimension
  // and scramble seed k + 1; the six in two four-lane passes.
  const __m128i a = scramble_reverse4(_mm_setr_epi32(int(point[wl_dim]), int(point[3]), int(point[4]), int(point[0])),
                                      _mm_loadu_si128(reinterpret_cast<const __m128i*>(camera_seeds_ + 1)));
  const __m128i b = scramble_reverse4(_mm_setr_epi32(int(point[1]), int(point[t_dim]), 0, 0),
                                      _mm_setr_epi32(int(camera_seeds_[5]), int(camera_seeds_[6]), 0, 0));
  alignas(16) float fa[4], fb[4];
  _mm_store_ps(fa, to_unit_float4(a));
  _mm_store_ps(fb, to_unit_float4(b));
  const uint32_t wl = uint32_t(_mm_cvtsi128_si32(a));
  CameraDimensions c;
  c.wavelength = to_unit_float(wl >> 2 | wl << 30);
  c.film = {fa[1], fa[2]};
  c.lens = {fa[3], fb[0]};
  c.time = fb[1];
  dim_ = 6;  // the dimensions 1..6 that the camera's get_1d/get_2d draws used to take
  return c;
}

}  // namespace sweep
