#include "steadyhand/game/snapshot.hpp"

#include "steadyhand/engine/rng.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/render/gl_context.hpp"
#include "steadyhand/render/renderer.hpp"

namespace sh {

std::uint64_t follower_seed(std::uint64_t session_seed) { return Rng::derive(session_seed, 0xf0110e5ULL); }

render::Scene snapshot_scene(const SnapshotOptions& opt) {
  Session session(opt.session);
  PathFollower follower(opt.follower, follower_seed(opt.session.seed));
  const double dt = session.model().params.dt;
  TickInput in;
  while (session.ticks() < opt.tick && !session.finished()) {
    in.pose = follower.next(session.pathway(), dt);
    session.step(in);
  }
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
