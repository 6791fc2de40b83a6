#pragma once
/// The HUD as it is drawn, as data: every panel, text and gauge with its place on the screen. The
/// renderer lays the HUD out with hud_layout() and draws what it returns, so what a test reads
/// here is what the screen shows (e.g. that a blind run's HUD has the same labels in the same
/// places under every method).
#include <cstdint>
#include <string>
#include <vector>

namespace sh::render {

struct Scene;

/// The HUD's fonts: the rows, the titles, the overlay's fixed-width lines.
enum class HudFont : std::uint8_t { Regular, Bold, Mono };

/// One element of the HUD. Coordinates in pixels, origin at the top left of the view.
struct HudItem {
  enum class Kind : std::uint8_t {
    Panel,         ///< the left panel's background
    Title,         ///< the panel's title (shrunk, then shortened with "…", to fit the panel)
    Status,        ///< the status word under the title (its dot and word)
    Row,           ///< a label at the left and its value at the right
    Gauge,         ///< a row with a bar under it
    Hint,          ///< the bottom-right hint and its background
    Overlay,       ///< the centred panel's background
    OverlayTitle,  ///< its title, centred
    OverlayLine,   ///< one of its lines
    Banner,        ///< the large centred text (the countdown)
    Timeline,      ///< the seek bar: its box is the bar's track, the value the text above it
  };
  Kind kind = Kind::Panel;
  /// What stays put: a row's or gauge's label, the title's text as drawn, an overlay line, the hint.
  std::string text;
  /// What changes while a run goes on: a row's or gauge's value, the status word, the banner.
  std::string value;
  float x = 0, y = 0, w = 0, h = 0;  ///< the element's box, px (a row: the whole row)
  HudFont font = HudFont::Regular;
  int font_px = 0;        ///< the text's size, px (0: no text)
  double fraction = 0.0;  ///< a gauge's fill or the timeline's position, [0, 1]
  double target = -1.0;   ///< the timeline's seek target, [0, 1]; < 0: none
  double warn_at = 2.0;   ///< a gauge's warning threshold (HudGauge::warn_at)
};

/// A text's size as drawn, px.
struct TextSize {
  float w = 0, h = 0;
};

/// Measures text as the renderer draws it (the renderer's own fonts; a test may use its own).
struct TextMeasure {
  virtual ~TextMeasure() = default;
  /// The size of `text` (UTF-8, not empty) in `font` at `font_px`.
  virtual TextSize size(const std::string& text, HudFont font, int font_px) = 0;
};

/// The HUD of `scene` laid out for scene.width × scene.height, in drawing order. The sizes scale
/// with the height (designed at 720 px).
std::vector<HudItem> hud_layout(const Scene& scene, TextMeasure& measure);

/// "Title", "Row", …
const char* hud_item_kind_name(HudItem::Kind k) noexcept;

}  // namespace sh::render
