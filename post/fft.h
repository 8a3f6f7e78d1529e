// Single-precision real FFTs of planes through FFTW3, with the half-spectrum layout FFTW uses
// (height rows x (width/2 + 1) columns). Plans are created once per (size, direction, thread count)
// under a mutex, because FFTW's planner is not thread-safe; executing a plan is, so any number of
// threads may transform different planes at the same time.
#pragma once
#include <complex>
#include <cstddef>

#include "post/plane.h"

namespace sweep::post {

using Complex = std::complex<float>;

// fftwf_malloc'd storage: FFTW's SIMD kernels need the same alignment at execution as at planning.
class AlignedComplex {
 public:
  AlignedComplex() = default;
  explicit AlignedComplex(size_t n);  // zero-filled
  struct Uninitialised {};
  AlignedComplex(size_t n, Uninitialised);  // for storage a transform overwrites at once
  AlignedComplex(const AlignedComplex& o);
  AlignedComplex& operator=(const AlignedComplex& o);
  AlignedComplex(AlignedComplex&& o) noexcept : p_(o.p_), n_(o.n_) { o.p_ = nullptr; o.n_ = 0; }
  AlignedComplex& operator=(AlignedComplex&& o) noexcept;
  ~AlignedComplex();
  Complex* data() { return p_; }
  const Complex* data() const { return p_; }
  size_t size() const { return n_; }
  Complex& operator[](size_t i) { return p_[i]; }
  const Complex& operator[](size_t i) const { return p_[i]; }

 private:
  Complex* p_ = nullptr;
  size_t n_ = 0;
};

// The DFT of a width x height real plane, X[ky][kx] = sum_{y,x} p(x,y) e^{-2 pi i (kx x/W + ky y/H)},
// unnormalised, for kx in [0, W/2] (the other half is its conjugate mirror).
struct Spectrum {
  int width = 0, height = 0;  // of the real plane
  AlignedComplex bins;        // height * cols()
  int cols() const { return width / 2 + 1; }
  Complex& at(int kx, int ky) { return bins[size_t(ky) * cols() + kx]; }
  const Complex& at(int kx, int ky) const { return bins[size_t(ky) * cols() + kx]; }
};

// Signed frequency index of row ky (ky for ky <= H/2, ky - H above), so |f| = hypot(kx/W, fy/H).
inline int signed_row_frequency(int ky, int height) { return ky <= height / 2 ? ky : ky - height; }

Spectrum forward_fft(const Plane& p);
// Normalised inverse: inverse_fft(forward_fft(p)) == p up to rounding. The c2r transform overwrites
// its input, so a spectrum passed as an rvalue is used as the scratch space instead of a copy.
Plane inverse_fft(Spectrum s);

// Threads each FFT may use (0: all cores). Takes effect for plans created afterwards.
void set_fft_threads(int n);
int fft_threads();

// A size >= n whose only prime factors are 2, 3, 5 and 7 (FFTW is fastest there).
int fft_friendly_size(int n);

}  // namespace sweep::post
