// Sprague (fifth-order polynomial) interpolation of uniformly spaced samples onto a grid `k` times
// finer, as CIE 15:2004 (§7.2.1.1) and CIE 167:2005 recommend for going from a 5 nm table to 1 nm:
// on each interval a quintic through six neighbouring nodes, with the two nodes missing at each end
// extrapolated by the CIE's coefficients. The input nodes are reproduced exactly; in the interior
// (two intervals away from each end) polynomials of degree ≤ 4 are reproduced exactly; at the ends
// the CIE extrapolation is exact for straight lines only.
//
// The build-time generator (renderer/tools/spectral_tables_gen.cpp) uses it to turn colord-data's
// 5 nm CIE 1931 colour-matching functions into the 1 nm functions, which the CIE's own 1 nm table
// (the standard, of which the 5 nm table is the abridgement) matches to within 1e-4 absolute.
#pragma once
#include <vector>

namespace sweep {

// `y` at x₀, x₀ + h, ..., x₀ + (n − 1) h (n ≥ 6); returns (n − 1) k + 1 values at steps h / k.
std::vector<double> sprague_interpolate(const std::vector<double>& y, int k);

}  // namespace sweep
