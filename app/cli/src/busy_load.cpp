#include "steadyhand/cli/busy_load.hpp"

#include <cmath>

namespace sh {

int default_load_threads() noexcept {
  const unsigned n = std::thread::hardware_concurrency();
  return n > 1 ? static_cast<int>(n) - 1 : 1;
}

BusyLoad::BusyLoad(int threads, std::size_t buffer_bytes) {
  if (threads < 1) threads = 1;
  const std::size_t n = buffer_bytes / sizeof(double);
  for (int k = 0; k < threads; ++k) {
    threads_.emplace_back([this, n, k] {
      std::vector<double> buf(n, 1.0 + k);
      double acc = 1.0;
      while (!stop_.load(std::memory_order_relaxed)) {
        // Floating-point work: a dependent chain the compiler cannot shorten.
        for (int i = 0; i < 20000; ++i) acc = std::sqrt(acc * 1.0000001 + 0.5);
        // Memory traffic: one read-modify-write per cache line across the whole buffer.
        for (std::size_t i = 0; i < n; i += 8) buf[i] = buf[i] * 0.999999 + acc * 1e-9;
        passes_.fetch_add(1, std::memory_order_relaxed);
      }
      // Keep the result observable so the loops are not optimised away.
      volatile double sink = acc + buf[0];
      (void)sink;
    });
  }
}

BusyLoad::~BusyLoad() { stop(); }

void BusyLoad::stop() noexcept {
  stop_.store(true, std::memory_order_relaxed);
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
}

}  // namespace sh
