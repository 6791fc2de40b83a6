#include "steadyhand/app/commands.hpp"
#include "steadyhand/app/play.hpp"
#include "steadyhand/app/render/render_frames.hpp"
#include "steadyhand/app/render/window.hpp"
#include "steadyhand/engine/errors.hpp"
#include "steadyhand/engine/number_format.hpp"

#include <cmath>
#include <cstdio>

namespace sh {

void add_play_command(CLI::App& app, CommandList& out) {
  struct Opts {
    PlayOptions play;
    std::string size = "1280x720";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "play", "Play the steady-hand game in a window (menu, countdown, run, results). Without a display it says "
              "so and runs the headless demo: the scripted follower plays one round, a PNG snapshot is written "
              "and the metrics are printed.");
  o->play.session.add_to(c);
  c->add_option("--size", o->size, "Window (or snapshot) size, WIDTHxHEIGHT pixels")->capture_default_str();
  c->add_option("--seconds", o->play.seconds, "Quit after this much wall time, s (0: run until Esc)")
      ->capture_default_str();
  c->add_option("--frames", o->play.frames, "Quit after this many frames (0: no limit)")->capture_default_str();
  c->add_flag("--autostart", o->play.autostart, "Skip the menu: start the first run at once");
  c->add_option("--countdown", o->play.countdown_s, "Countdown before a run, s")->capture_default_str();
  c->add_option("--ticks-per-frame", o->play.ticks_per_frame,
                "Step this many 1 ms ticks per frame instead of real time (reproducible frames, for tests)")
      ->capture_default_str();
  c->add_option("--screenshot", o->play.screenshot, "Window: write the last frame (back buffer) to this PNG");
  c->add_flag("--headless", o->play.headless, "Run the headless demo even when a display exists");
  c->add_option("--snapshot", o->play.snapshot, "Headless demo: the PNG snapshot to write")->capture_default_str();
  c->add_option("--samples", o->play.samples,
                "Multisample anti-aliasing samples (1 = off; 0 = auto: 4 on a GPU, 1 on llvmpipe)")
      ->capture_default_str();
  out.push_back({c, [o] {
                   PlayOptions p = o->play;
                   render::parse_size("--size", o->size, &p.width, &p.height);
                   if (!(p.seconds >= 0) || !std::isfinite(p.seconds))
                     throw InputError("--seconds " + format_double(p.seconds) + ": must be >= 0");
                   if (p.frames < 0) throw InputError("--frames: must be >= 0");
                   if (!(p.countdown_s >= 0) || !std::isfinite(p.countdown_s))
                     throw InputError("--countdown " + format_double(p.countdown_s) + ": must be >= 0");
                   if (p.ticks_per_frame < 0 || p.ticks_per_frame > 1000)
                     throw InputError("--ticks-per-frame: must be 0..1000");
                   if (p.samples < 0 || p.samples > 16) throw InputError("--samples: must be 0..16");
                   p.session.build();  // bad options are errors before any window opens
                   if (p.headless) return play_headless(p);
                   std::string why;
                   if (!render::display_available(&why)) {
                     std::printf("play: no display (%s): running the headless demo instead\n", why.c_str());
                     return play_headless(p);
                   }
                   return play_window(p);
                 }});
}

}  // namespace sh
