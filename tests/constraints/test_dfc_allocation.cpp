// The 6-DOF step allocates nothing: counted by replacing the global operator new in this binary.
#include "steadyhand/constraints/coupled.hpp"
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/constraints/so3.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <utility>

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

long allocations_of_steps(Method m) {
  const DfcModel model = DfcModel::make(m);
  DfcState s;
  Pose tool, target;
  long coupled = 0;
  const long before = g_allocations.load();
  for (int k = 0; k < 10000; ++k) {
    tool.p = Vec3(std::sin(k * 0.01), 0.5 * k * 0.001, 1.0);
    tool.q = exp_map(Vec3(0.1 * std::sin(k * 0.003), 0.05, 0.0));
    coupled += dfc_step(model, s, tool, target).coupled;
  }
  const long n = g_allocations.load() - before;
  if (m == Method::DFC6C) {
    EXPECT_GT(coupled, 100) << "the coupled projection ran";
  }
  return n;
}

TEST(DfcAllocation, SixDofStepAllocatesNothing) { EXPECT_EQ(allocations_of_steps(Method::DFC6), 0); }

TEST(DfcAllocation, CoupledStepAllocatesNothing) {
  EXPECT_EQ(allocations_of_steps(Method::DFC6C), 0);
  static_assert(noexcept(dfc_step(std::declval<const DfcModel&>(), std::declval<DfcState&>(),
                                  std::declval<const Pose&>(), std::declval<const Pose&>())));
  static_assert(noexcept(
      project_coupled(std::declval<const Vec3&>(), std::declval<const Vec3&>(), std::declval<const CoupledSet&>())));
}

}  // namespace
}  // namespace sh
