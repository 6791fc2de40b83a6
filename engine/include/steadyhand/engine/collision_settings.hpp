#pragma once
/// Settings of the ring–wire collision model. Units: mm.

namespace sh {

/// Shape and range of the ring–wire collision query. Plain data; RingWireCollider validates it.
struct CollisionSettings {
  /// Inner radius of the ring (mm): half the 14 mm inner diameter. Major radius = inner + tube.
  double ring_inner_radius = 7.0;
  /// Radius of the ring's tube (mm), > 0.
  double ring_tube_radius = 1.5;
  /// Radius of the wire around its centreline (mm), > 0: half the 8 mm wire diameter.
  double wire_radius = 4.0;
  /// Separations (mm) up to this are measured; farther reports beyond_range. > 0.
  double max_separation = 10.0;
  /// Capsule chords approximating the torus, ≥ 3. The capsule ring is within
  /// chord_deviation_bound(inner + tube, chords) of the true torus: 0.0365 mm for the defaults.
  int chord_count = 24;
  /// Most wire segments update_wire accepts without truncating (≥ 1; the initial centreline's
  /// segment count is accepted too if larger). Storage is sized once, at construction.
  int max_segments = 1000;
};

}  // namespace sh
