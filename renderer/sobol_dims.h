// The first kSobolDims dimensions of the Sobol' sequence with Joe and Kuo's direction numbers
// (new-joe-kuo-6.21201: primitive polynomials x, x+1, x²+x+1, x³+x+1, x³+x²+1, x⁴+x+1 and their
// initial m_i), for the sampler's joint camera set. The first 2^m points of dimensions 0..s−1 are
// a (t, m, s)-net with t = Σ (degree − 1): t = 0 for two dimensions, 1 for three, 3 for four, 5
// for five, 8 for six. Joe and Kuo chose the m_i to make the two-dimensional projections good.
#pragma once
#include <cstdint>

namespace sweep {

constexpr int kSobolDims = 6;

// Point `index` of Sobol' dimension `dim` (0 ≤ dim < kSobolDims) as 32-bit fixed point, bit
// reversed: bit 0 holds the point's most significant bit. The Owen scramble in the sampler works
// on reversed values, so the hot path never reverses twice.
uint32_t sobol_reversed(int dim, uint32_t index);
// All kSobolDims dimensions of point `index` at once (one call per camera sample, not six).
void sobol_reversed_all(uint32_t index, uint32_t out[kSobolDims]);

// The same point in ordinary bit order (for tests and reference code).
uint32_t sobol_point(int dim, uint32_t index);

}  // namespace sweep
