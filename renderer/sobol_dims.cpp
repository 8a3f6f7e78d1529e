#include "renderer/sobol_dims.h"

#include <array>

namespace sweep {
namespace {

// Joe & Kuo's table rows d = 2..6 (degree s, coefficient bits a, initial m_1..m_s); dimension 0
// (their d = 1) is van der Corput, every m_k = 1.
struct JoeKuoRow {
  int s;
  uint32_t a;
  uint32_t m[4];
};
constexpr JoeKuoRow kRows[kSobolDims - 1] = {
    {1, 0, {1}}, {2, 1, {1, 3}}, {3, 1, {1, 3, 1}}, {3, 2, {1, 1, 1}}, {4, 1, {1, 1, 3, 3}}};

uint32_t reverse32(uint32_t v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0F0F0F0Fu) | ((v & 0x0F0F0F0Fu) << 4);
  return __builtin_bswap32(v);
}

// Direction numbers v_k = m_k · 2^(32−k), k = 1..32, by the Bratley-Fox recurrence
// m_k = 2a_1 m_{k−1} ⊕ 4a_2 m_{k−2} ⊕ … ⊕ 2^(s−1) a_{s−1} m_{k−s+1} ⊕ 2^s m_{k−s} ⊕ m_{k−s}.
std::array<uint32_t, 32> direction_numbers(int dim) {
  std::array<uint64_t, 33> m{};
  if (dim == 0) {
    m.fill(1);
  } else {
    const JoeKuoRow& r = kRows[dim - 1];
    for (int k = 1; k <= r.s; ++k) m[k] = r.m[k - 1];
    for (int k = r.s + 1; k <= 32; ++k) {
      uint64_t v = m[k - r.s] ^ (m[k - r.s] << r.s);
      for (int j = 1; j < r.s; ++j)
        if (r.a >> (r.s - 1 - j) & 1) v ^= m[k - j] << j;
      m[k] = v;
    }
  }
  std::array<uint32_t, 32> v{};
  for (int k = 1; k <= 32; ++k) v[k - 1] = uint32_t(m[k] << (32 - k));
  return v;
}

// The map index → point is linear over GF(2): the XOR of one entry per index byte. A bit loop
// would branch on random index bits, which mispredicts half the time.
struct ReversedByteTables {
  uint32_t t[kSobolDims][4][256];
  ReversedByteTables() {
    for (int d = 0; d < kSobolDims; ++d) {
      auto v = direction_numbers(d);
      for (int b = 0; b < 4; ++b)
        for (uint32_t x = 0; x < 256; ++x) {
          uint32_t r = 0;
          for (int k = 0; k < 8; ++k)
            if (x >> k & 1) r ^= reverse32(v[8 * b + k]);
          t[d][b][x] = r;
        }
    }
  }
};
const ReversedByteTables kTables;

}  // namespace

uint32_t sobol_reversed(int dim, uint32_t index) {
  const auto& t = kTables.t[dim];
  uint32_t r = t[0][index & 0xFF];
  if (index > 0xFF)  // more than 256 samples a pixel
    r ^= t[1][index >> 8 & 0xFF] ^ t[2][index >> 16 & 0xFF] ^ t[3][index >> 24];
  return r;
}

void sobol_reversed_all(uint32_t index, uint32_t out[kSobolDims]) {
  for (int d = 0; d < kSobolDims; ++d) out[d] = sobol_reversed(d, index);
}

uint32_t sobol_point(int dim, uint32_t index) { return reverse32(sobol_reversed(dim, index)); }

}  // namespace sweep
