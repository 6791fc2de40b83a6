// The renderer draws the expected image: fixed scenes off-screen against stored references.
#include "render_support.hpp"

#include <gtest/gtest.h>

#include <set>

namespace sh::render::test {
namespace {

TEST(RenderReference, FixedSceneMatchesItsReference) {
  const std::string err = check_reference("fixed_scene", render_offscreen(fixed_scene()));
  EXPECT_TRUE(err.empty()) << err;
}

TEST(RenderReference, ContactSceneMatchesItsReference) {
  Scene s = fixed_scene();
  s.contact = true;
  s.status = "RUNNING  \u00b7  CONTACT";
  const std::string err = check_reference("contact_scene", render_offscreen(s));
  EXPECT_TRUE(err.empty()) << err;
}

TEST(RenderReference, OverlaySceneMatchesItsReference) {
  Scene s = fixed_scene();
  s.overlay_title = "Keys";
  s.overlay = {"Esc      quit", "P        pause"};
  s.banner = "3";
  const std::string err = check_reference("overlay_scene", render_offscreen(s));
  EXPECT_TRUE(err.empty()) << err;
}

// The comparison can fail: the same scene with the ring moved by 4 mm, or a different HUD value,
// is not accepted as the reference.
TEST(RenderReference, AlteredSceneIsRejected) {
  if (blessing()) GTEST_SKIP() << "blessing";
  const Image ref = read_png(reference_dir() + "/fixed_scene.png");
  Scene moved = fixed_scene();
  moved.ring.p.x() += 4.0;
  ImageDiff d = compare_images(render_offscreen(moved), ref, kTolerance);
  EXPECT_GT(d.fraction_over(), kMaxFractionOver);
  Scene text = fixed_scene();
  text.hud[1].value = "0.80 mm";
  d = compare_images(render_offscreen(text), ref, kTolerance);
  EXPECT_GT(d.pixels_over, 0u);
}

TEST(RenderReference, WireTurnsRedWhileTheRingTouchesIt) {
  Scene s = fixed_scene(320, 180);
  s.hud.clear();
  s.gauges.clear();
  s.title.clear();
  s.status.clear();
  s.hint.clear();
  const Image off = render_offscreen(s);
  s.contact = true;
  const Image on = render_offscreen(s);
  // Over the whole frame the contact image is redder where the images differ (the wire only).
  long redder = 0, differing = 0;
  for (std::size_t i = 0; i < off.rgba.size(); i += 4) {
    if (off.rgba[i] == on.rgba[i] && off.rgba[i + 1] == on.rgba[i + 1] && off.rgba[i + 2] == on.rgba[i + 2]) continue;
    ++differing;
    if (on.rgba[i] - on.rgba[i + 1] > off.rgba[i] - off.rgba[i + 1]) ++redder;
  }
  EXPECT_GT(differing, 500);
  EXPECT_GT(redder, differing * 9 / 10);
}

TEST(RenderReference, SizeAndResizeFollowTheScene) {
  auto ctx = create_offscreen_context(200, 100);
  Renderer r;
  Scene s = fixed_scene(200, 100);
  r.draw(s);
  Image a;
  r.read_pixels(200, 100, a);
  EXPECT_EQ(a.width, 200);
  ctx->resize(300, 150);
  s.width = 300;
  s.height = 150;
  r.draw(s);
  r.read_pixels(300, 150, a);
  EXPECT_EQ(a.height, 150);
  // Not blank: the floor, the wire and the HUD give many distinct colours.
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4)
    colours.insert(std::uint32_t(a.rgba[i]) << 16 | std::uint32_t(a.rgba[i + 1]) << 8 | a.rgba[i + 2]);
  EXPECT_GT(colours.size(), 500u);
  EXPECT_NE(ctx->description().find("OSMesa"), std::string::npos);
}

}  // namespace
}  // namespace sh::render::test
