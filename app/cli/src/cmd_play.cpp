#include "steadyhand/cli/commands.hpp"
#include "steadyhand/game/play.hpp"
#include "steadyhand/render/render_frames.hpp"
#include "steadyhand/render/window.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace sh {

namespace {

// Storage for the options that override the settings file: each applies only when given.
struct Overrides {
  std::string settings;
  std::string size;
  int samples = 0;
  double countdown_s = 0;
  std::string device;
  int participant = 0;
  std::string w5d_address;
  bool blind = false;
  bool no_record = false;
  std::string record_dir;
  double spin_us = 0;
  bool no_fifo = false;
  bool no_sound = false;
  double volume = 0;
};

bool given(CLI::App* c, const char* name) { return c->get_option(name)->count() > 0; }

}  // namespace

void add_play_command(CLI::App& app, CommandList& out) {
  struct Opts {
    PlayOptions play;
    Overrides o;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "play", "Play the steady-hand game in a window (menu, countdown, run, results) with any input device, every "
              "run recorded. Settings come from --settings (default: assets/game.toml); options given here override "
              "them. Without a display it says so and runs the headless demo: the scripted participant plays one "
              "round, the run is recorded, a PNG snapshot is written and the metrics are printed.");
  add_session_options(c, o->play.session);
  c->add_option("--settings", o->o.settings, "Game settings TOML (default: <assets>/game.toml)");
  c->add_option("--size", o->o.size, "Window (or snapshot) size, WIDTHxHEIGHT pixels (settings: window.width/height)");
  c->add_option("--device,-D", o->o.device, "Input device of the window game: " + device_names() + " (settings: game.device)");
  c->add_option("--participant", o->o.participant, "--device scripted: participant index (settings: game.participant)");
  c->add_option("--w5d-address", o->o.w5d_address, "--device w5d: a.b.c.d[:port] (default: discover by broadcast)");
  c->add_flag("--blind", o->o.blind, "Blind runs: a random method each run, not shown (settings: game.blind)");
  c->add_flag("--no-record", o->o.no_record, "Do not record the runs (settings: record.enabled)");
  c->add_option("--record-dir", o->o.record_dir, "Folder of the recordings (settings: record.dir)");
  c->add_option("--seconds", o->play.seconds, "Quit after this much wall time, s (0: run until Esc)")
      ->capture_default_str();
  c->add_option("--frames", o->play.frames, "Quit after this many frames (0: no limit)")->capture_default_str();
  c->add_flag("--autostart", o->play.autostart, "Skip the menu: start the first run at once");
  c->add_option("--countdown", o->o.countdown_s, "Countdown before a run, s (settings: game.countdown_s)");
  c->add_option("--ticks-per-frame", o->play.ticks_per_frame,
                "No haptic thread: step this many 1 ms ticks per frame on the main thread (reproducible frames, "
                "for tests)")
      ->capture_default_str();
  c->add_option("--screenshot", o->play.screenshot, "Window: write the last frame (back buffer) to this PNG");
  c->add_flag("--headless", o->play.headless, "Run the headless demo even when a display exists");
  c->add_option("--snapshot", o->play.snapshot, "Headless demo: the PNG snapshot to write")->capture_default_str();
  c->add_option("--samples", o->o.samples,
                "Multisample anti-aliasing samples (1 = off; 0 = auto: 4 on a GPU, 1 on llvmpipe; settings: "
                "window.samples)");
  c->add_option("--spin-us", o->o.spin_us, "Haptic thread: busy-wait before each deadline, us (settings: haptic.spin_us)");
  c->add_flag("--no-fifo", o->o.no_fifo, "Haptic thread: do not ask for SCHED_FIFO (settings: haptic.fifo)");
  c->add_flag("--no-sound", o->o.no_sound, "No buzz while the ring touches the wire (settings: audio.enabled)");
  c->add_option("--volume", o->o.volume, "Buzz volume, [0, 1] (settings: audio.volume)");
  out.push_back({c, [o, c] {
                   PlayOptions p = o->play;
                   const Overrides& ov = o->o;
                   // The file first, then every option given on the command line over it.
                   std::string file = ov.settings;
                   if (file.empty()) {
                     file = default_settings_path(p.session.assets);
                     if (!std::filesystem::exists(file)) file.clear();  // another assets folder without one
                   }
                   GameSettings g = file.empty() ? GameSettings{} : load_game_settings(file);
                   if (given(c, "--pathway")) g.pathway = p.session.pathway;
                   else p.session.pathway = g.pathway;
                   if (given(c, "--method")) g.method = p.session.method;
                   else p.session.method = g.method;
                   if (given(c, "--seed")) g.seed = p.session.seed;
                   else p.session.seed = g.seed;
                   if (given(c, "--size")) render::parse_size("--size", ov.size, &g.width, &g.height);
                   if (given(c, "--samples")) {
                     if (ov.samples < 0 || ov.samples > 16) throw InputError("--samples: must be 0..16");
                     g.samples = ov.samples;
                   }
                   if (given(c, "--countdown")) {
                     if (!(ov.countdown_s >= 0) || !std::isfinite(ov.countdown_s))
                       throw InputError("--countdown " + format_double(ov.countdown_s) + ": must be >= 0");
                     g.countdown_s = ov.countdown_s;
                   }
                   if (given(c, "--device")) g.device = find_device(ov.device).name;
                   if (given(c, "--participant")) {
                     if (ov.participant < 0) throw InputError("--participant: must be >= 0");
                     g.participant = ov.participant;
                   }
                   if (given(c, "--w5d-address")) g.w5d_address = ov.w5d_address;
                   if (ov.blind) g.blind = true;
                   if (ov.no_record) g.record = false;
                   if (given(c, "--record-dir")) g.record_dir = ov.record_dir;
                   if (given(c, "--spin-us")) {
                     if (!(ov.spin_us >= 0) || !(ov.spin_us < 1000))
                       throw InputError("--spin-us " + format_double(ov.spin_us) + ": must be in [0, 1000)");
                     g.haptic_spin_us = ov.spin_us;
                   }
                   if (ov.no_fifo) g.haptic_fifo = false;
                   if (ov.no_sound) g.audio_enabled = false;
                   if (given(c, "--volume")) {
                     if (!(ov.volume >= 0) || !(ov.volume <= 1))
                       throw InputError("--volume " + format_double(ov.volume) + ": must be in [0, 1]");
                     g.audio_volume = ov.volume;
                   }
                   g.record_dir = resolve_record_dir(g.record_dir);
                   p.settings = g;
                   if (!(p.seconds >= 0) || !std::isfinite(p.seconds))
                     throw InputError("--seconds " + format_double(p.seconds) + ": must be >= 0");
                   if (p.frames < 0) throw InputError("--frames: must be >= 0");
                   if (p.ticks_per_frame < 0 || p.ticks_per_frame > 1000)
                     throw InputError("--ticks-per-frame: must be 0..1000");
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
