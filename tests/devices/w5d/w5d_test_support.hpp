#pragma once
// Shared helpers of the W5D client tests.
#include "steadyhand/devices/w5d/w5d_device.hpp"

namespace sh::test {

/// The first good sample of up to 50 zero-wrench exchanges, or the 50th: a loaded machine may
/// make a reply miss its budget, which is not what the tests that use this are about.
inline DeviceSample first_good(W5dDevice& dev) {
  DeviceSample s = dev.exchange(Wrench{});
  for (int i = 1; i < 50 && s.fault != DeviceFault::None; ++i) s = dev.exchange(Wrench{});
  return s;
}

}  // namespace sh::test
