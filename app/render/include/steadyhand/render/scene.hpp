#pragma once
/// What the renderer draws: plain data, independent of the Session (scene_from.hpp builds one from
/// a session). World frame as in the engine, +z up; lengths in mm.
#include "steadyhand/constraints/types.hpp"

#include <string>
#include <vector>

namespace sh::render {

/// A perspective camera. +z is up unless `up` says otherwise.
struct Camera {
  Vec3 eye = Vec3(90.0, -260.0, 140.0);  ///< mm
  Vec3 centre = Vec3(90.0, 0.0, -5.0);   ///< the point looked at, mm
  Vec3 up = Vec3::UnitZ();
  double fov_y_rad = 0.6;  ///< vertical field of view, rad
  double near_mm = 10.0;
  double far_mm = 4000.0;
  /// Horizontal shift of the image, in half-widths (NDC): > 0 moves the view centre right, to
  /// leave room for the HUD panel on the left.
  double shift_x = 0.0;
};

/// One HUD row: a label and its value, e.g. {"separation", "1.42 mm"}.
struct HudLine {
  std::string label;
  std::string value;
};

/// A horizontal gauge on the HUD: value/max fills it (clamped), drawn in `warn` colour past `warn_at`.
struct HudGauge {
  std::string label;      ///< e.g. "force"
  std::string value;      ///< the text shown beside it, e.g. "1.21 N"
  double fraction = 0.0;  ///< [0, 1]
  double warn_at = 2.0;   ///< fraction above which the gauge turns red (> 1: never)
};

/// A seek bar along the bottom of the view (the replay viewer): where the replay stands, and the
/// line of text above it.
struct HudTimeline {
  bool show = false;
  double fraction = 0.0;  ///< the position shown, [0, 1]
  double target = -1.0;   ///< a seek under way: where it goes, [0, 1]; < 0: none
  std::string text;       ///< e.g. "12.35 s / 60.00 s  ·  tick 12350 / 60000  ·  1x"
};

struct Scene {
  int width = 1280;  ///< pixels
  int height = 720;  ///< pixels

  /// The wire: centreline points (mm) and tube radius (mm). Drawn as a lit tube.
  std::vector<Vec3> wire;
  double wire_radius_mm = 4.0;
  /// True while the ring touches the wire: the wire changes colour.
  bool contact = false;

  /// The ring (a torus in the tool xy-plane, axis tool +z) at its pose.
  Pose ring;
  double ring_inner_radius_mm = 7.0;
  double ring_tube_radius_mm = 1.5;

  /// The constraint's target pose, drawn as a translucent ghost ring.
  bool show_target = true;
  Pose target;
  /// Markers at the start and the far end (the goal) of the wire.
  bool show_end_markers = true;

  /// Height of the floor that receives the shadows, mm.
  double floor_z_mm = -60.0;
  /// The floor area that receives shadows, mm: x0, y0, x1, y1. Zero size: fitted to the wire.
  /// Keep it constant over a sequence so the shadows do not shimmer.
  double floor_rect[4] = {0.0, 0.0, 0.0, 0.0};
  Camera camera;

  /// Top-left title, e.g. "DFC6  ·  S-curve".
  std::string title;
  std::vector<HudLine> hud;
  std::vector<HudGauge> gauges;
  /// A status word under the title, e.g. "RUNNING", "PAUSED".
  std::string status;
  /// A centred panel (help, menu, results); empty: none.
  std::vector<std::string> overlay;
  std::string overlay_title;
  /// Large centred text (the countdown); empty: none.
  std::string banner;
  /// Bottom-right hint line, e.g. "H: help".
  std::string hint;
  /// The seek bar (drawn only when timeline.show).
  HudTimeline timeline;
};

}  // namespace sh::render
