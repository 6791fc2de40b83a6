// `steadyhand record`: a headless session recorded to a replay file.
#include "steadyhand/cli/cmd_record.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/base/utc_time.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/devices/haptic/haptic_tick.hpp"
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/replays/writer.hpp"

#include <cstdio>

namespace sh {

void RecordArgs::add_options(CLI::App& c) {
  add_session_options(c, session);
  c.add_option("--device", device,
               "Input, a simulated device: follower (the kinematic follower's pose is the tool pose), "
               "handle-follower (its pose is the hand target of the simulated handle), scripted (the simulated "
               "participant)")
      ->capture_default_str();
  c.add_option("--participant", participant, "--device scripted: participant index in the default population")
      ->capture_default_str()
      ->check(int_range(0, 1000000));
  add_duration_option(c, duration);
  c.add_option("--out,-o", out, "The replay file to write")->required()->check(output_file());
  c.add_option("--chunk-ticks", chunk_ticks, "Ticks per chunk, 1..4096 (1000 = 1 s: the most a crash loses)")
      ->capture_default_str()
      ->check(int_range(1, kReplayMaxTicksPerChunk));
  c.add_option("--keyframe-interval", keyframe_interval, "Ticks between recorded state hashes")
      ->capture_default_str()
      ->check(int_range(1));
  add_follower_options(c, follow);
}

int run(const RecordArgs& a) {
  validate(a.follow);
  // An unknown name is told the simulated devices only: record drives no other.
  const DeviceEntry* named = device_named(a.device);
  if (!named)
    throw InputError("--device '" + a.device + "': unknown device (expected one of " + device_names(true) + ")");
  const DeviceEntry& entry = *named;
  if (!entry.simulated)
    throw InputError("--device '" + a.device + "': record drives a simulated device (one of " + device_names(true) +
                     "); a device with a person at it is played with `steadyhand play`");
  SessionConfig cfg = a.session.build();
  cfg.input = entry.input;
  Session session(cfg);
  const std::unique_ptr<Device> device =
      entry.make(simulated_device_options(session, cfg.seed, static_cast<int>(a.participant), a.follow));

  RecordingOptions ro;
  ro.path = a.out;
  ro.header.device = a.device;
  ro.header.device_settings = device->settings();
  ro.header.program_version = STEADYHAND_VERSION;
  ro.header.ticks_per_chunk = a.chunk_ticks;
  ro.header.keyframe_interval = a.keyframe_interval;
  ro.header.run.origin = "record";
  ro.header.run.utc_start = utc_now_iso8601();
  RecordingWriter writer(cfg, ro);

  const double dt = session.model().params.dt;
  // The device's untimed ticks; a failed push stops the run: close() reports the failure.
  HapticTick tick(session, *device);
  const RunResult run = tick.run_untimed([&](const HapticTickRecord& r) { return writer.push_waiting(r.replay); },
                                         {.max_ticks = ticks_in(a.duration, dt)});
  // A headless run has no loop clock: the summary has no timing.
  RunSummary summary = run_summary(run);
  summary.utc_end = utc_now_iso8601();
  writer.close(summary);
  std::printf("record: %llu ticks (%s s) of %s on '%s' (%s, seed %llu, %s) -> %s\n",
              static_cast<unsigned long long>(session.ticks()),
              format_double(static_cast<double>(session.ticks()) * dt).c_str(),
              std::string(method_name(cfg.method)).c_str(), cfg.pathway.name.c_str(), a.device.c_str(),
              static_cast<unsigned long long>(cfg.seed), phase_name(session.phase()), a.out.c_str());
  std::printf("record: %llu bytes in %llu chunks, final state hash %s\n",
              static_cast<unsigned long long>(writer.bytes_written()),
              static_cast<unsigned long long>(writer.chunks_written()), hex64(session.state_hash()).c_str());
  return 0;
}

}  // namespace sh
