// The headless demo: the scripted participant plays one round as fast as the machine allows (the
// same Session::step as the haptic thread; no real-time thread is needed without a device), the
// run is recorded, a mid-run frame is rendered off-screen to PNG and the metrics are printed.
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/devices/haptic/haptic_tick.hpp"
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/game/play.hpp"
#include "steadyhand/game/play_recording.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/game/snapshot.hpp"

#include <cstdio>

namespace sh {

int play_headless(const PlayOptions& opt) {
  const GameSettings& g = opt.settings;
  SessionConfig cfg = opt.session.build();
  const auto participant = static_cast<std::uint64_t>(g.participant);
  // The participant of `steadyhand participant` and the study, with the same seeds.
  const DeviceEntry& entry = device_entry(DeviceKind::Scripted);
  cfg.input = entry.input;
  Session session(cfg);
  const std::unique_ptr<Device> device = entry.make(simulated_device_options(session, cfg.seed, g.participant, {}));
  std::unique_ptr<PlayRecorder> recorder;
  if (g.record)
    recorder = std::make_unique<PlayRecorder>(cfg, std::string(method_name(cfg.method)), g.record_dir, entry.name,
                                              device->settings());
  // The state is hashed where the recording keeps a hash (its keyframes), else only at the end.
  session.set_hash_interval(recorder ? recorder->keyframe_interval() : 0);
  const double dt = session.model().params.dt;
  // One round: until the far end or the rules' time-out. The frame is taken half-way along.
  render::Scene frame;
  bool have_frame = false;
  HapticTick tick(session, *device);
  const RunResult run = tick.run_untimed([&](const HapticTickRecord& r) {
    if (recorder) recorder->push_waiting(r.replay);
    if (!have_frame && session.progress() >= 0.5) {
      frame = render::scene_from(session, session.last(), {}, g.width, g.height);
      have_frame = true;
    }
    return true;
  });
  if (!have_frame) frame = render::scene_from(session, session.last(), {}, g.width, g.height);
  RecordingSummary rec;
  if (recorder) rec = recorder->close(run_summary(run), run.state_hash);
  write_snapshot_png(frame, opt.snapshot, g.samples > 0 ? g.samples : 4);
  const Metrics& m = session.metrics();
  std::printf("play: pathway '%s', %s, scripted participant %llu, seed %llu: %s after %.3f s\n",
              cfg.pathway.name.c_str(), std::string(method_name(cfg.method)).c_str(),
              static_cast<unsigned long long>(participant), static_cast<unsigned long long>(cfg.seed),
              phase_name(session.phase()), double(session.ticks()) * dt);
  std::printf(
      "play: completion %.3f s, mean separation %.3f mm, contact %.1f %%, mean power %.3f mW, absorbed %.3f mJ\n",
      m.completion_s, m.mean_separation_mm(), m.contact_percent(), m.mean_power_mW(), m.energy_absorbed_mJ);
  if (recorder) std::printf("play: %s\n", rec.describe().c_str());
  std::printf("play: snapshot %s\n", opt.snapshot.c_str());
  return rec.complete ? 0 : 1;
}

}  // namespace sh
