#include "steadyhand/game/snapshot.hpp"

#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/render/gl_context.hpp"
#include "steadyhand/render/renderer.hpp"

namespace sh {

render::Scene snapshot_scene(const SnapshotOptions& opt) {
  Session session(opt.session);
  RunLoop(session).run(FollowerInput(opt.follower, opt.session.seed), {.max_ticks = opt.tick});
  return render::scene_from(session, session.last(), {}, opt.width, opt.height);
}

void write_snapshot_png(const render::Scene& scene, const std::string& path, int samples) {
  auto ctx = render::create_offscreen_context(scene.width, scene.height);
  render::RendererOptions ro;
  ro.samples = samples;
  render::Renderer r(ro);
  r.draw(scene);
  render::Image img;
  r.read_pixels(scene.width, scene.height, img);
  render::write_png(path, img);
}

}  // namespace sh
