#pragma once
/// `steadyhand snapshot`: one frame of a session, rendered off-screen.
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/engine/session.hpp"
#include "steadyhand/render/scene.hpp"

#include <cstdint>
#include <string>

namespace sh {

struct SnapshotOptions {
  SessionConfig session;
  FollowerSettings follower;
  std::uint64_t tick = 4000;  ///< ticks stepped before the frame (1 ms each)
  int width = 1280;           ///< pixels
  int height = 720;
  int samples = 4;  ///< MSAA samples
};

/// Builds the session, steps it opt.tick ticks (or until it finishes) with the PathFollower as
/// input, and returns the scene of its last state.
render::Scene snapshot_scene(const SnapshotOptions& opt);

/// Renders the scene off-screen and writes it as a PNG (atomically). Throws InputError on an
/// unwritable path, std::runtime_error when no off-screen context can be made.
void write_snapshot_png(const render::Scene& scene, const std::string& path, int samples = 4);

}  // namespace sh
