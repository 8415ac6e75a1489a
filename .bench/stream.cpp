// A STREAM-like triad, a[i] = b[i] + s * c[i], for the roofline of the step
// (docs/performance.md, "Roofline of the step"). Usage: stream MIB_PER_ARRAY PASSES REPS
// Runs on omp_get_max_threads() threads (OMP_NUM_THREADS), arrays first touched by the threads
// that stream them (static schedule, as the triad). Each repetition times PASSES triads;
// prints the median, lowest and highest of REPS repetitions in GB/s, counting 3 x 8 bytes per
// element as STREAM does (the write-allocate read of a is not counted: the hardware may move
// 4 x 8 bytes).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

int main(int argc, char** argv) {
  const std::size_t mib = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 2048;
  const int passes = argc > 2 ? std::atoi(argv[2]) : 1;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 5;
  const std::int64_t n = static_cast<std::int64_t>(mib * (std::size_t{1} << 20) / sizeof(double));
  std::unique_ptr<double[]> A(new double[n]), B(new double[n]), C(new double[n]);
  double *a = A.get(), *b = B.get(), *c = C.get();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    a[i] = 0.0;
    b[i] = 1.0;
    c[i] = 2.0;
  }
  const double s = 3.0;
  // One untimed pass (page faults, caches).
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
  std::vector<double> gbps;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int p = 0; p < passes; ++p) {
#pragma omp parallel for schedule(static)
      for (std::int64_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
      c[p % n] += 1e-300;  // keeps the passes from being merged
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    gbps.push_back(3.0 * sizeof(double) * static_cast<double>(n) * passes / sec / 1e9);
  }
  if (!(a[n / 2] == 7.0)) {
    std::fprintf(stderr, "stream: wrong result %g\n", a[n / 2]);
    return 1;
  }
  std::vector<double> sorted = gbps;
  std::sort(sorted.begin(), sorted.end());
  std::printf("threads=%d mib_per_array=%zu passes=%d reps=%d triad_GBps_median=%.1f lowest=%.1f highest=%.1f all=",
              omp_get_max_threads(), mib, passes, reps, sorted[sorted.size() / 2], sorted.front(), sorted.back());
  for (std::size_t q = 0; q < gbps.size(); ++q) std::printf("%s%.1f", q ? "," : "", gbps[q]);
  std::printf("\n");
  return 0;
}
