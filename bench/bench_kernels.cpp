// bench/: Google Benchmark microbenchmarks of the fused collide-stream kernels.
//
// Every operator (bgk, rr, kbc) x real type (float, double) x lattice side (256: in cache,
// 2048: out of cache) x OpenMP threads (1, 2), named "op/real/side/threads:N". Counters:
//   MLUPS              cell updates per second in millions, wall-time rate: all the cells
//                      of all timed sweeps over the sum of their times;
//   MLUPS_median       the same from the median time of one sweep;
//   bandwidth_copy_GBs median bandwidth of a 9-read / 9-write copy with non-temporal stores
//                      over arrays of the lattice's size (18 streams, no read-for-ownership);
//   bandwidth_rmw_GBs  median bandwidth of the kernel's own access pattern: an in-place
//                      read-modify-write of nine slot arrays of the lattice's size
//                      (2*9*cells*sizeof(real) bytes per pass);
//   roofline_fraction  MLUPS_median * 2*9*sizeof(real) bytes / max(copy, rmw): 1 means the
//                      kernel moves its minimal traffic as fast as the faster of the two
//                      probes does (median-based, like the bandwidths).
// Both probes run between the sweeps of the same benchmark (interleaved: sweep, copy, rmw),
// so all three see the same machine state.
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "lbm/kernel.hpp"

using namespace lbstall;

namespace {

using bench::Clock;
using bench::median;

// An array of n elements on 2 MiB boundaries (huge pages where the system gives them),
// first touched by the threads in the probes' static schedule.
template <typename T>
std::unique_ptr<T, void (*)(void*)> probe_array(std::size_t n, T value_of(std::size_t)) {
  constexpr std::size_t kAlign = 2 << 20;
  const std::size_t bytes = (n * sizeof(T) + kAlign - 1) / kAlign * kAlign;
  std::unique_ptr<T, void (*)(void*)> a(static_cast<T*>(std::aligned_alloc(kAlign, bytes)), std::free);
  if (!a) throw std::bad_alloc();
  T* p = a.get();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(n); ++k) p[k] = value_of(static_cast<std::size_t>(k));
  return a;
}

// Eighteen streams like one sweep: dst_i[k] = src_i[k] for nine arrays, stores bypassing
// the cache (no read-for-ownership, as in the in-place kernel).
template <typename T>
class CopyProbe {
 public:
  explicit CopyProbe(std::size_t n) : n_((n + 63) / 64 * 64) {
    for (auto* set : {&src_, &dst_})
      for (int i = 0; i < 9; ++i) set->push_back(probe_array<T>(n_, [](std::size_t k) { return T(k % 7); }));
  }
  // Bytes per second of one pass.
  double measure() {
    const auto t0 = Clock::now();
    const std::ptrdiff_t blocks = static_cast<std::ptrdiff_t>(n_ * sizeof(T) / 64);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t b = 0; b < blocks; ++b)
      for (int i = 0; i < 9; ++i) {
        const char* s = reinterpret_cast<const char*>(src_[i].get()) + 64 * b;
        char* d = reinterpret_cast<char*>(dst_[i].get()) + 64 * b;
#if defined(__AVX512F__)
        _mm512_stream_si512(reinterpret_cast<__m512i*>(d), _mm512_load_si512(s));
#else
        _mm256_stream_si256(reinterpret_cast<__m256i*>(d), _mm256_load_si256(reinterpret_cast<const __m256i*>(s)));
        _mm256_stream_si256(reinterpret_cast<__m256i*>(d + 32), _mm256_load_si256(reinterpret_cast<const __m256i*>(s + 32)));
#endif
      }
    _mm_sfence();
    const double dt = bench::seconds_since(t0);
    return 18.0 * n_ * sizeof(T) / dt;
  }

 private:
  std::size_t n_;
  std::vector<std::unique_ptr<T, void (*)(void*)>> src_, dst_;
};

// The in-place kernel's streams: s_i[k] = s_i[k] * a + b for nine arrays, each 64-byte
// block of the nine read and written back, the blocks in OpenMP's static schedule as the
// copy's. a = b = 1/2 draws every value towards 1: no denormals, no overflow.
template <typename T>
class RmwProbe {
 public:
  explicit RmwProbe(std::size_t n) : n_((n + 63) / 64 * 64) {
    for (int i = 0; i < 9; ++i) s_.push_back(probe_array<T>(n_, [](std::size_t k) { return T(1 + k % 7); }));
  }
  // Bytes per second of one pass (each value read once and written once).
  double measure() {
    constexpr std::ptrdiff_t V = 64 / sizeof(T);
    const T a = T(0.5), c = T(0.5);
    T* __restrict s0 = s_[0].get();
    T* __restrict s1 = s_[1].get();
    T* __restrict s2 = s_[2].get();
    T* __restrict s3 = s_[3].get();
    T* __restrict s4 = s_[4].get();
    T* __restrict s5 = s_[5].get();
    T* __restrict s6 = s_[6].get();
    T* __restrict s7 = s_[7].get();
    T* __restrict s8 = s_[8].get();
    const auto t0 = Clock::now();
    const std::ptrdiff_t blocks = static_cast<std::ptrdiff_t>(n_) / V;
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t b = 0; b < blocks; ++b) {
      const std::ptrdiff_t k0 = b * V;
#pragma omp simd aligned(s0, s1, s2, s3, s4, s5, s6, s7, s8 : 64)
      for (std::ptrdiff_t k = k0; k < k0 + V; ++k) {
        s0[k] = s0[k] * a + c;
        s1[k] = s1[k] * a + c;
        s2[k] = s2[k] * a + c;
        s3[k] = s3[k] * a + c;
        s4[k] = s4[k] * a + c;
        s5[k] = s5[k] * a + c;
        s6[k] = s6[k] * a + c;
        s7[k] = s7[k] * a + c;
        s8[k] = s8[k] * a + c;
      }
    }
    const double dt = bench::seconds_since(t0);
    benchmark::DoNotOptimize(s0[n_ - 1]);
    return 18.0 * n_ * sizeof(T) / dt;
  }

 private:
  std::size_t n_;
  std::vector<std::unique_ptr<T, void (*)(void*)>> s_;
};

template <typename T>
void run(benchmark::State& state, CollisionKind kind, int side, int threads) {
  bench::set_threads(threads);
  Block<T> b(side, side);
  // A gently sheared state: realistic, free of denormals.
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      T g[d2q9::Q];
      equilibrium(T(0), T(0.05 * std::sin(0.01 * y)), T(0.02 * std::cos(0.013 * x)), g);
      b.store(x, y, g);
    }
  CopyProbe<T> copy(static_cast<std::size_t>(side) * side);
  RmwProbe<T> rmw(static_cast<std::size_t>(side) * side);
  const Relaxation r{kind, 1 / 0.55};
  bench::Timings sweeps;
  std::vector<double> copy_bw, rmw_bw;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    step(b, r);
    sweeps.add(bench::seconds_since(t0));
    state.PauseTiming();
    copy_bw.push_back(copy.measure());
    rmw_bw.push_back(rmw.measure());
    state.ResumeTiming();
  }
  const double cells = double(side) * side;
  const double mlups_median = cells / sweeps.median() / 1e6;
  const double copy_median = median(copy_bw), rmw_median = median(rmw_bw);
  state.counters["MLUPS"] = cells * double(sweeps.size()) / sweeps.total() / 1e6;
  state.counters["MLUPS_median"] = mlups_median;
  state.counters["bandwidth_copy_GBs"] = copy_median / 1e9;
  state.counters["bandwidth_rmw_GBs"] = rmw_median / 1e9;
  state.counters["roofline_fraction"] = mlups_median * 1e6 * 2 * 9 * sizeof(T) / std::max(copy_median, rmw_median);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * cells));
}

template <typename T>
void register_all(const char* real) {
  for (CollisionKind kind : {CollisionKind::bgk, CollisionKind::rr, CollisionKind::kbc})
    for (int side : {256, 2048})
      for (int threads : {1, 2}) {
        const std::string nm = std::string(name(kind)) + "/" + real + "/" + std::to_string(side) +
                               "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(nm.c_str(), [=](benchmark::State& s) { run<T>(s, kind, side, threads); })
            ->Unit(benchmark::kMillisecond);
      }
}

}  // namespace

int main(int argc, char** argv) {
  return bench::run_main(argc, argv, []<typename T>(const char* real) { register_all<T>(real); });
}
