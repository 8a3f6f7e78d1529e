#include "renderer/sampler.h"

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
  v = ((v >> 8) & 0x00FF00FFu) | ((v & 0x00FF00FFu) << 8);
  return (v >> 16) | (v << 16);
}

uint32_t owen_scramble(uint32_t v, uint32_t seed) {
  // A Laine-Karras style hash applied to the reversed bits: each bit is flipped by a function of
  // the bits above it only, which is exactly a nested uniform scramble.
  v = reverse_bits(v);
  v ^= v * 0x3d20adeau;
  v += seed;
  v *= (seed >> 16) | 1u;
  v ^= v * 0x05526c56u;
  v ^= v * 0x53a22864u;
  return reverse_bits(v);
}

uint32_t permutation_element(uint32_t i, uint32_t l, uint32_t p) {
  uint32_t w = l - 1;
  w |= w >> 1;
  w |= w >> 2;
  w |= w >> 4;
  w |= w >> 8;
  w |= w >> 16;
  do {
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
  } while (i >= l);
  return (i + p) % l;
}

uint32_t sobol_dim0(uint32_t index) { return reverse_bits(index); }

uint32_t sobol_dim1(uint32_t index) {
  // Generator matrix of the second Sobol' dimension: direction numbers v_{k+1} = v_k ^ (v_k >> 1).
  uint32_t r = 0;
  for (uint32_t v = 1u << 31; index; index >>= 1, v ^= v >> 1)
    if (index & 1) r ^= v;
  return r;
}

static float to_unit_float(uint32_t v) { return std::min(float(v) * 0x1p-32f, kOneMinusEpsilon); }

float Sampler::get_1d() {
  uint64_t h = hash_combine(pixel_hash_, dim_++);
  uint32_t idx = permutation_element(index_ % spp_, spp_, uint32_t(h));
  return to_unit_float(owen_scramble(sobol_dim0(idx), uint32_t(h >> 32)));
}

Vec2 Sampler::get_2d() {
  uint64_t h = hash_combine(pixel_hash_, dim_);
  dim_ += 2;
  uint32_t idx = permutation_element(index_ % spp_, spp_, uint32_t(h));
  uint64_t h2 = mix_bits(h);
  return {to_unit_float(owen_scramble(sobol_dim0(idx), uint32_t(h >> 32))),
          to_unit_float(owen_scramble(sobol_dim1(idx), uint32_t(h2)))};
}

}  // namespace sweep
