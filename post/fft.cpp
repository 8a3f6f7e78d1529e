#include "post/fft.h"

#include <fftw3.h>
#include <sys/mman.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <thread>
#include <tuple>

namespace sweep::post {
namespace {

std::atomic<int> g_threads{0};

int resolved_threads() {
  int n = g_threads.load();
  if (n <= 0) n = int(std::max(1u, std::thread::hardware_concurrency()));
  return n;
}

// FFTW's parallel loops, run on TBB's pool instead of FFTW's own, whose pthread_create result is
// never checked: under an address-space limit a worker that could not start was waited for
// forever (a 512² `sweep convolve` hung at 72-76 MiB). TBB reports a worker it cannot start by
// throwing; the exception must not unwind through FFTW's C frames, and the transform must still be
// whole, so any job that did not finish runs here, inline. (std::thread per job would also do, but starting
// threads made a 2048² deconvolution 15-25 % slower; TBB's pool is already warm.)
void parallel_loop(void* (*work)(char*), char* jobdata, size_t elsize, int njobs, void*) noexcept {
  std::unique_ptr<std::atomic<bool>[]> done(new (std::nothrow) std::atomic<bool>[size_t(std::max(njobs, 0))]());
  if (!done) {  // not even a few bytes to spare: run the jobs one after another
    for (int i = 0; i < njobs; ++i) work(jobdata + elsize * size_t(i));
    return;
  }
  auto run = [&](int i) {
    work(jobdata + elsize * size_t(i));
    done[size_t(i)].store(true, std::memory_order_release);
  };
  try {
    tbb::parallel_for(0, njobs, run, tbb::simple_partitioner());
  } catch (...) {
    // parallel_for has waited for every job it started, so none is still running.
    for (int i = 0; i < njobs; ++i)
      if (!done[size_t(i)].load(std::memory_order_acquire)) run(i);
  }
}

// FFTW aborts the process when one of its own allocations fails (its malloc asserts: exit 134 at a
// 68-80 MiB address-space limit for a 512² convolution, 216 MiB for 2048²). Planning and buffered
// plans allocate a few MiB at most (measured: ~3 MiB for 512², in 0.5 MiB row buffers), so FFTW is
// entered only while the address space holds 16 MiB (planning) or the array once more plus 16 MiB
// (execution) for each call inside it: channels are transformed in parallel, and the last to enter
// checks room for all, so together they cannot run out. Otherwise we report 'not enough memory'
// ourselves. mmap, not malloc: a probe through malloc would move glibc's mmap threshold and change
// how every later allocation is served.
std::atomic<size_t> g_bytes_inside_fftw{0};

class FftwEntry {
 public:
  explicit FftwEntry(size_t array_bytes) : need_(array_bytes + (size_t(16) << 20)) {
    const size_t all = g_bytes_inside_fftw.fetch_add(need_) + need_;
    void* p = mmap(nullptr, all, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) {
      g_bytes_inside_fftw.fetch_sub(need_);
      throw std::bad_alloc();
    }
    munmap(p, all);
  }
  ~FftwEntry() { g_bytes_inside_fftw.fetch_sub(need_); }
  FftwEntry(const FftwEntry&) = delete;
  FftwEntry& operator=(const FftwEntry&) = delete;

 private:
  size_t need_;
};

// Plans are kept for the life of the process: a handful of sizes is all any command uses, and
// keeping them makes repeated transforms (Richardson-Lucy, per-channel loops) plan-free.
struct PlanCache {
  std::mutex mutex;
  bool threads_initialised = false;
  std::map<std::tuple<int, int, bool, int>, fftwf_plan> plans;

  fftwf_plan get(int w, int h, bool forward) {
    int nthreads = resolved_threads();
    std::lock_guard<std::mutex> lock(mutex);
    if (!threads_initialised) {
      fftwf_init_threads();
      fftwf_threads_set_callback(parallel_loop, nullptr);
      // Our mutex only orders our own planning; this also protects FFTW's planner from any other
      // code in the process that plans without taking it.
      fftwf_make_planner_thread_safe();
      threads_initialised = true;
    }
    auto key = std::make_tuple(w, h, forward, nthreads);
    auto it = plans.find(key);
    if (it != plans.end()) return it->second;
    // FFTW_ESTIMATE never touches the arrays, so scratch arrays of the right alignment suffice.
    size_t nreal = size_t(w) * h, ncomplex = size_t(h) * (w / 2 + 1);
    float* r = fftwf_alloc_real(nreal);
    fftwf_complex* c = fftwf_alloc_complex(ncomplex);
    fftwf_plan p = nullptr;
    try {
      if (!r || !c) throw std::bad_alloc();
      FftwEntry entry(0);  // the planner's own tables and plans
      fftwf_plan_with_nthreads(nthreads);
      p = forward ? fftwf_plan_dft_r2c_2d(h, w, r, c, FFTW_ESTIMATE) : fftwf_plan_dft_c2r_2d(h, w, c, r, FFTW_ESTIMATE);
    } catch (...) {
      fftwf_free(r);
      fftwf_free(c);
      throw;
    }
    fftwf_free(r);
    fftwf_free(c);
    if (!p) throw std::runtime_error("FFTW could not plan a " + std::to_string(w) + "x" + std::to_string(h) + " transform");
    plans.emplace(key, p);
    return p;
  }
};

PlanCache& plan_cache() {
  static PlanCache cache;
  return cache;
}

struct AlignedReal {
  float* p;
  explicit AlignedReal(size_t n) : p(fftwf_alloc_real(n)) {
    if (!p) throw std::bad_alloc();
  }
  ~AlignedReal() { fftwf_free(p); }
};

}  // namespace

AlignedComplex::AlignedComplex(size_t n, Uninitialised) : n_(n) {
  p_ = reinterpret_cast<Complex*>(fftwf_alloc_complex(n));
  if (!p_ && n) throw std::bad_alloc();
}

AlignedComplex::AlignedComplex(size_t n) : AlignedComplex(n, Uninitialised{}) { std::fill(p_, p_ + n, Complex(0.f)); }

AlignedComplex::AlignedComplex(const AlignedComplex& o) : AlignedComplex(o.n_, Uninitialised{}) {
  std::copy(o.p_, o.p_ + o.n_, p_);
}

AlignedComplex& AlignedComplex::operator=(const AlignedComplex& o) {
  if (this != &o) *this = AlignedComplex(o);
  return *this;
}

AlignedComplex& AlignedComplex::operator=(AlignedComplex&& o) noexcept {
  std::swap(p_, o.p_);
  std::swap(n_, o.n_);
  return *this;
}

AlignedComplex::~AlignedComplex() { fftwf_free(p_); }

Spectrum forward_fft(const Plane& p) {
  Spectrum s;
  s.width = p.width;
  s.height = p.height;
  s.bins = AlignedComplex(size_t(p.height) * s.cols(), AlignedComplex::Uninitialised{});
  AlignedReal in(p.size());
  std::memcpy(in.p, p.px.data(), p.size() * sizeof(float));
  fftwf_plan plan = plan_cache().get(p.width, p.height, true);
  {
    FftwEntry entry(s.bins.size() * sizeof(Complex));
    fftwf_execute_dft_r2c(plan, in.p, reinterpret_cast<fftwf_complex*>(s.bins.data()));
  }
  return s;
}

Plane inverse_fft(Spectrum s) {
  AlignedReal out(size_t(s.width) * s.height);
  fftwf_plan plan = plan_cache().get(s.width, s.height, false);
  {
    FftwEntry entry(s.bins.size() * sizeof(Complex));
    fftwf_execute_dft_c2r(plan, reinterpret_cast<fftwf_complex*>(s.bins.data()), out.p);
  }
  Plane p(s.width, s.height);
  const float scale = 1.f / float(size_t(s.width) * s.height);
  for (size_t i = 0; i < p.size(); ++i) p.px[i] = out.p[i] * scale;
  return p;
}

void set_fft_threads(int n) { g_threads.store(std::max(0, n)); }
int fft_threads() { return resolved_threads(); }

int fft_friendly_size(int n) {
  for (int m = std::max(1, n);; ++m) {
    int r = m;
    for (int f : {2, 3, 5, 7})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

}  // namespace sweep::post
