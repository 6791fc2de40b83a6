#include "steadyhand/cli/commands.hpp"
#include "steadyhand/render/render_frames.hpp"
#include "steadyhand/game/snapshot.hpp"
#include "steadyhand/base/errors.hpp"

#include <cstdio>

namespace sh {

void add_snapshot_command(CLI::App& app, CommandList& out) {
  struct Opts {
    SessionOptions session;
    std::uint64_t tick = 4000;
    std::string size = "1280x720";
    std::string out;
    int samples = 4;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "snapshot", "Render one frame of a session off-screen (OSMesa, no display needed) to a PNG: the session is "
                  "stepped --tick ticks with the built-in path follower as input.");
  add_session_options(c, o->session);
  c->add_option("--tick,-t", o->tick, "Ticks (1 ms) to step before the frame")->capture_default_str();
  c->add_option("--size", o->size, "Image size, WIDTHxHEIGHT pixels")->capture_default_str();
  c->add_option("--samples", o->samples, "Multisample anti-aliasing samples (1 = off)")->capture_default_str();
  c->add_option("--out,-o", o->out, "Output PNG file (written atomically)")->required();
  out.push_back({c, [o] {
                   SnapshotOptions s;
                   render::parse_size("--size", o->size, &s.width, &s.height);
                   if (o->samples < 1 || o->samples > 16) throw InputError("--samples: must be 1..16");
                   s.session = o->session.build();
                   s.tick = o->tick;
                   s.samples = o->samples;
                   const render::Scene scene = snapshot_scene(s);
                   write_snapshot_png(scene, o->out, s.samples);
                   std::printf("snapshot: %s (%dx%d, pathway '%s', tick %llu)\n", o->out.c_str(), s.width, s.height,
                               s.session.pathway.name.c_str(), static_cast<unsigned long long>(s.tick));
                   return 0;
                 }});
}

}  // namespace sh
