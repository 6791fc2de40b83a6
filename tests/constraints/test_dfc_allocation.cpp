// The 6-DOF step allocates nothing: counted by replacing the global operator new in this binary.
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/constraints/so3.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace sh {
namespace {

TEST(DfcAllocation, SixDofStepAllocatesNothing) {
  const DfcModel model = DfcModel::make(Method::DFC6);
  DfcState s;
  Pose tool, target;
  const long before = g_allocations.load();
  for (int k = 0; k < 10000; ++k) {
    tool.p = Vec3(std::sin(k * 0.01), 0.5 * k * 0.001, 1.0);
    tool.q = exp_map(Vec3(0.1 * std::sin(k * 0.003), 0.05, 0.0));
    dfc_step(model, s, tool, target);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace sh
