#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include <LinearMath/btAlignedAllocator.h>

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long long> g_new{0};
std::atomic<long long> g_bullet{0};

void* bullet_alloc(std::size_t size) {
  g_bullet.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size);
}
void bullet_free(void* p) { std::free(p); }

void* counted_new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_new.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* counted_new_aligned(std::size_t size, std::align_val_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_new.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(align);
  const std::size_t rounded = (size + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded == 0 ? a : rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, std::align_val_t a) { return counted_new_aligned(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return counted_new_aligned(size, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace sh::test {

void start_counting_allocations() noexcept {
  g_new = 0;
  g_bullet = 0;
  btAlignedAllocSetCustom(bullet_alloc, bullet_free);
  g_counting = true;
}

AllocationCount stop_counting_allocations() noexcept {
  g_counting = false;
  btAlignedAllocSetCustom(nullptr, nullptr);  // back to Bullet's malloc/free defaults
  return {g_new.load(), g_bullet.load()};
}

}  // namespace sh::test
