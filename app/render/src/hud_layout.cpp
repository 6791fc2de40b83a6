// The HUD's layout: the left panel (title, status, rows, gauges), the hint, the centred overlay
// and the banner, placed as the renderer draws them (renderer.cpp's draw_hud walks this list).
#include "steadyhand/render/hud_layout.hpp"

#include "steadyhand/render/scene.hpp"

#include <algorithm>
#include <cmath>

namespace sh::render {

namespace {

using Kind = HudItem::Kind;

/// The HUD's sizes: they scale with the window height (designed at 720 px).
struct Metrics {
  float k;                       // the scale
  int f_title, f_body, f_small;  // font sizes, px
  float pad, line;               // panel padding and row height, px
};

Metrics metrics(int height) {
  const float k = std::clamp(float(height) / 720.0f, 0.6f, 2.5f);
  return {k, int(std::lround(24 * k)), int(std::lround(16 * k)), int(std::lround(14 * k)), 14 * k, std::round(24 * k)};
}

HudItem item(Kind kind, float x, float y, float w, float h) {
  HudItem i;
  i.kind = kind;
  i.x = x;
  i.y = y;
  i.w = w;
  i.h = h;
  return i;
}

// The title in the panel's width: a smaller font first (down to the rows' small size), then cut
// at a character boundary with "…" until it fits.
void fit_title(HudItem& t, float avail, int f_title, int f_small, TextMeasure& m) {
  t.font = HudFont::Bold;
  t.font_px = f_title;
  float w = m.size(t.text, t.font, t.font_px).w;
  if (w > avail) {
    t.font_px = std::max(f_small, int(std::floor(float(f_title) * avail / w)));
    w = m.size(t.text, t.font, t.font_px).w;
  }
  std::string s = t.text;
  while (w > avail && !s.empty()) {
    // Drop the last UTF-8 character (its continuation bytes, then its lead byte) and the spaces
    // before it.
    while (!s.empty() && (static_cast<unsigned char>(s.back()) & 0xC0) == 0x80) s.pop_back();
    if (!s.empty()) s.pop_back();
    while (!s.empty() && s.back() == ' ') s.pop_back();
    t.text = s + "\u2026";
    w = m.size(t.text, t.font, t.font_px).w;
  }
  t.w = w;
}

void panel(const Scene& s, const Metrics& m, TextMeasure& measure, std::vector<HudItem>& out) {
  const float k = m.k, pad = m.pad, line = m.line;
  const float px = 16 * k, py = 16 * k, pw = 340 * k;
  const float ph = pad * 2 + (s.title.empty() ? 0 : 34 * k) + (s.status.empty() ? 0 : line + 4 * k) +
                   line * float(s.hud.size()) + (s.gauges.empty() ? 0 : 6 * k) + 42 * k * float(s.gauges.size());
  out.push_back(item(Kind::Panel, px, py, pw, ph));
  float y = py + pad;
  const float x = px + pad, w = pw - 2 * pad;
  if (!s.title.empty()) {
    HudItem t = item(Kind::Title, x, y, 0, 34 * k);
    t.text = s.title;
    fit_title(t, w, m.f_title, m.f_small, measure);
    out.push_back(t);
    y += 34 * k;
  }
  if (!s.status.empty()) {
    HudItem st = item(Kind::Status, x, y, 16 * k + measure.size(s.status, HudFont::Bold, m.f_small).w, line);
    st.value = s.status;
    st.font = HudFont::Bold;
    st.font_px = m.f_small;
    out.push_back(st);
    y += line + 4 * k;
  }
  for (const HudLine& l : s.hud) {
    HudItem r = item(Kind::Row, x, y, w, line);
    r.text = l.label;
    r.value = l.value;
    r.font_px = m.f_body;
    out.push_back(r);
    y += line;
  }
  if (!s.gauges.empty()) y += 6 * k;
  for (const HudGauge& g : s.gauges) {
    HudItem r = item(Kind::Gauge, x, y, w, 42 * k);
    r.text = g.label;
    r.value = g.value;
    r.font_px = m.f_small;
    r.fraction = std::clamp(g.fraction, 0.0, 1.0);
    r.warn_at = g.warn_at;
    out.push_back(r);
    y += 42 * k;
  }
}

void overlay(const Scene& s, const Metrics& m, int vw, int vh, TextMeasure& measure, std::vector<HudItem>& out) {
  const float k = m.k, pad = m.pad;
  const int f_ot = int(std::lround(28 * k)), f_ol = int(std::lround(17 * k));
  const float tw = s.overlay_title.empty() ? 0.0f : measure.size(s.overlay_title, HudFont::Bold, f_ot).w;
  float w = tw;
  for (const std::string& l : s.overlay)
    if (!l.empty()) w = std::max(w, measure.size(l, HudFont::Mono, f_ol).w);
  w += 4 * pad;
  const float lh = std::round(26 * k);
  const float h = 3 * pad + (s.overlay_title.empty() ? 0 : 48 * k) + lh * float(s.overlay.size());
  const float x = (float(vw) - w) / 2, y0 = (float(vh) - h) / 2;
  out.push_back(item(Kind::Overlay, x, y0, w, h));
  float y = y0 + 1.5f * pad;
  if (!s.overlay_title.empty()) {
    HudItem t = item(Kind::OverlayTitle, (float(vw) - tw) / 2, y, tw, 48 * k);
    t.text = s.overlay_title;
    t.font = HudFont::Bold;
    t.font_px = f_ot;
    out.push_back(t);
    y += 48 * k;
  }
  for (const std::string& l : s.overlay) {
    HudItem t = item(Kind::OverlayLine, x + 2 * pad, y, w - 4 * pad, lh);
    t.text = l;
    t.font = HudFont::Mono;
    t.font_px = f_ol;
    out.push_back(t);
    y += lh;
  }
}

}  // namespace

std::vector<HudItem> hud_layout(const Scene& s, TextMeasure& measure) {
  std::vector<HudItem> out;
  const int vw = s.width, vh = s.height;
  const Metrics m = metrics(vh);
  const float k = m.k, pad = m.pad;
  if (!s.title.empty() || !s.hud.empty() || !s.gauges.empty()) panel(s, m, measure, out);
  if (!s.hint.empty()) {
    const float hw = measure.size(s.hint, HudFont::Regular, m.f_small).w;
    HudItem h = item(Kind::Hint, float(vw) - hw - 2 * pad - 16 * k, float(vh) - 40 * k, hw + 2 * pad, 28 * k);
    h.text = s.hint;
    h.font_px = m.f_small;
    out.push_back(h);
  }
  if (s.timeline.show) {
    // Across the bottom, above the hint: a track as wide as the view less its margins.
    const float x = 16 * k, w = float(vw) - 32 * k, y = float(vh) - 40 * k - 22 * k;
    HudItem t = item(Kind::Timeline, x, y, w, 10 * k);
    t.value = s.timeline.text;
    t.font_px = m.f_small;
    t.fraction = std::clamp(s.timeline.fraction, 0.0, 1.0);
    t.target = s.timeline.target < 0 ? -1.0 : std::clamp(s.timeline.target, 0.0, 1.0);
    out.push_back(t);
  }
  if (!s.overlay.empty() || !s.overlay_title.empty()) overlay(s, m, vw, vh, measure, out);
  if (!s.banner.empty()) {
    const int f_b = int(std::lround(140 * k));
    const TextSize t = measure.size(s.banner, HudFont::Bold, f_b);
    HudItem b = item(Kind::Banner, (float(vw) - t.w) / 2, (float(vh) - t.h) / 2, t.w, t.h);
    b.value = s.banner;
    b.font = HudFont::Bold;
    b.font_px = f_b;
    out.push_back(b);
  }
  return out;
}

const char* hud_item_kind_name(HudItem::Kind k) noexcept {
  switch (k) {
    case Kind::Panel:
      return "Panel";
    case Kind::Title:
      return "Title";
    case Kind::Status:
      return "Status";
    case Kind::Row:
      return "Row";
    case Kind::Gauge:
      return "Gauge";
    case Kind::Hint:
      return "Hint";
    case Kind::Overlay:
      return "Overlay";
    case Kind::OverlayTitle:
      return "OverlayTitle";
    case Kind::OverlayLine:
      return "OverlayLine";
    case Kind::Banner:
      return "Banner";
    case Kind::Timeline:
      return "Timeline";
  }
  return "?";
}

}  // namespace sh::render
