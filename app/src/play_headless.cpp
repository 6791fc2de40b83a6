#include "steadyhand/app/play.hpp"
#include "steadyhand/app/render/scene_from.hpp"
#include "steadyhand/app/run.hpp"
#include "steadyhand/app/snapshot.hpp"

#include <cstdio>

namespace sh {

int play_headless(const PlayOptions& opt) {
  const SessionConfig cfg = opt.session.build();
  validate(opt.follower);
  Session session(cfg);
  PathFollower follower(opt.follower, follower_seed(cfg.seed));
  const double dt = session.model().params.dt;
  // One round: until the far end or the rules' time-out. The frame is taken half-way along.
  render::Scene frame;
  bool have_frame = false;
  TickInput in;
  while (!session.finished()) {
    in.pose = follower.next(session.pathway(), dt);
    const TickOutput& out = session.step(in);
    if (!have_frame && out.progress >= 0.5) {
      frame = render::scene_from(session, out, {}, opt.width, opt.height);
      have_frame = true;
    }
  }
  if (!have_frame) frame = render::scene_from(session, session.last(), {}, opt.width, opt.height);
  write_snapshot_png(frame, opt.snapshot, opt.samples > 0 ? opt.samples : 4);
  const Metrics& m = session.metrics();
  std::printf("play: pathway '%s', %s, seed %llu: %s after %.3f s\n", cfg.pathway.name.c_str(),
              std::string(method_name(cfg.method)).c_str(), static_cast<unsigned long long>(cfg.seed),
              phase_name(session.phase()), double(session.ticks()) * dt);
  std::printf("play: completion %.3f s, mean separation %.3f mm, contact %.1f %%, mean power %.3f mW, absorbed %.3f mJ\n",
              m.completion_s, m.mean_separation_mm(), m.contact_percent(), m.mean_power_mW(), m.energy_absorbed_mJ);
  std::printf("play: snapshot %s\n", opt.snapshot.c_str());
  return 0;
}

}  // namespace sh
