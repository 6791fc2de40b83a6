// `steadyhand record`: a headless session recorded to a replay file.
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/devices/record_input_source.hpp"
#include "steadyhand/engine/headless_run.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/replays/writer.hpp"

#include <cmath>
#include <cstdio>

namespace sh {

void add_record_command(CLI::App& app, CommandList& out) {
  struct Opts {
    SessionOptions session;
    FollowerSettings follow;
    std::string device = "follower";
    std::uint64_t participant = 0;
    double duration = 10.0;
    std::string out;
    std::uint32_t chunk_ticks = 1000;
    std::uint32_t keyframe_interval = 100;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "record", "Run one session headless and record it to a replay file (replays/FORMAT.md), written "
                "crash-safely as FILE.partial and renamed to FILE when complete.");
  add_session_options(c, o->session);
  c->add_option("--device", o->device,
                "Input: follower (the kinematic follower's pose is the tool pose), handle-follower (its pose "
                "is the hand target of the simulated handle), scripted (the simulated participant)")
      ->capture_default_str();
  c->add_option("--participant", o->participant, "--device scripted: participant index in the default population")
      ->capture_default_str();
  c->add_option("--duration,-d", o->duration, "Stop after this much simulated time, s (or at completion)")
      ->capture_default_str();
  c->add_option("--out,-o", o->out, "The replay file to write")->required();
  c->add_option("--chunk-ticks", o->chunk_ticks, "Ticks per chunk, 1..4096 (1000 = 1 s: the most a crash loses)")
      ->capture_default_str();
  c->add_option("--keyframe-interval", o->keyframe_interval, "Ticks between recorded state hashes")->capture_default_str();
  c->add_option("--follow-speed", o->follow.speed_mm_s, "Follower: progress along the wire, mm/s")->capture_default_str();
  c->add_option("--follow-offset", o->follow.lateral_offset_mm, "Follower: lateral offset, mm")->capture_default_str();
  c->add_option("--follow-lag", o->follow.lag_s, "Follower: lag time constant, s")->capture_default_str();
  c->add_option("--follow-wobble", o->follow.wobble_mm, "Follower: wobble amplitude, mm")->capture_default_str();
  c->add_option("--follow-tilt", o->follow.tilt_rad, "Follower: orientation wobble, rad")->capture_default_str();
  out.push_back({c, [o] {
                   if (!(o->duration > 0) || !std::isfinite(o->duration))
                     throw InputError("--duration " + format_double(o->duration) + ": must be a positive number of seconds");
                   if (o->chunk_ticks == 0 || o->chunk_ticks > kReplayMaxTicksPerChunk)
                     throw InputError("--chunk-ticks " + std::to_string(o->chunk_ticks) + ": must be in 1..4096");
                   if (o->keyframe_interval == 0) throw InputError("--keyframe-interval 0: must be >= 1");
                   validate(o->follow);
                   SessionConfig cfg = o->session.build();
                   auto source = make_record_source(o->device, o->follow, cfg.seed, o->participant);
                   cfg.input = source->kind();
                   Session session(cfg);

                   RecordingOptions ro;
                   ro.path = o->out;
                   ro.header.device = o->device;
                   ro.header.device_settings = source->settings();
                   ro.header.program_version = STEADYHAND_VERSION;
                   ro.header.ticks_per_chunk = o->chunk_ticks;
                   ro.header.keyframe_interval = o->keyframe_interval;
                   RecordingWriter writer(cfg, ro);

                   const double dt = session.model().params.dt;
                   const auto max_ticks = static_cast<std::uint64_t>(std::llround(o->duration / dt));
                   TickInput in;
                   while (session.ticks() < max_ticks && !session.finished()) {
                     in.pose = source->next(session, dt);
                     const TickRecord rec = make_tick_record(in, session.step(in));
                     if (!writer.push_waiting(rec)) break;  // close() reports a failure
                   }
                   writer.close();
                   std::printf("record: %llu ticks (%s s) of %s on '%s' (%s, seed %llu, %s) -> %s\n",
                               static_cast<unsigned long long>(session.ticks()),
                               format_double(static_cast<double>(session.ticks()) * dt).c_str(),
                               std::string(method_name(cfg.method)).c_str(), cfg.pathway.name.c_str(), o->device.c_str(),
                               static_cast<unsigned long long>(cfg.seed), phase_name(session.phase()), o->out.c_str());
                   std::printf("record: %llu bytes in %llu chunks, final state hash %s\n",
                               static_cast<unsigned long long>(writer.bytes_written()),
                               static_cast<unsigned long long>(writer.chunks_written()),
                               hex64(session.state_hash()).c_str());
                   return 0;
                 }});
}

}  // namespace sh
