// `steadyhand replay`: re-simulate a recording and check every recorded state hash, or run its
// inputs through another method (the counterfactual).
#include "steadyhand/cli/cmd_replay.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/cli/run_json.hpp"
#include "steadyhand/engine/headless_run.hpp"
#include "steadyhand/game/replay_viewer.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/render/render_frames.hpp"
#include "steadyhand/render/window.hpp"
#include "steadyhand/replays/driver.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cstdio>

namespace sh {

namespace {

std::string replay_json(const ReplayOutcome& r) {
  RunOptions ro;
  ro.session = r.config;
  auto j = nlohmann::ordered_json::parse(run_result_json(ro, r.run));
  j["hash_checks"] = r.hash_checks;
  j["diverged"] = r.divergence.has_value();
  if (r.divergence) {
    const ReplayDivergence& d = *r.divergence;
    j["first_divergence"] = {{"tick", d.tick},
                             {"last_matching_tick", d.last_match ? nlohmann::ordered_json(*d.last_match) : nullptr},
                             {"recorded_hash", hex64(d.recorded_hash)},
                             {"replayed_hash", hex64(d.replayed_hash)},
                             {"what", d.what}};
  } else {
    j["first_divergence"] = nullptr;
  }
  j["counterfactual"] = r.counterfactual;
  j["recorded_method"] = std::string(method_name(r.header.config.method));
  j["truncated"] = !r.complete;
  return j.dump(2);
}

// A one-line progress indicator on stderr, only when it is a terminal.
struct Progress {
  bool on = ::isatty(2) != 0;
  int last = -1;
  void operator()(std::uint64_t done, std::uint64_t total) {
    if (!on || total == 0) return;
    const int pct = static_cast<int>(100 * done / total);
    if (pct == last) return;
    last = pct;
    std::fprintf(stderr, "\rreplay: %3d %%", pct);
    std::fflush(stderr);
  }
  void finish() const {
    if (on && last >= 0) std::fprintf(stderr, "\r             \r");
  }
};

// --render: a scene kept every 1/fps s of simulated time while replaying, rendered afterwards.
struct ReplayFrames {
  int width = 0, height = 0;
  std::vector<render::Scene> scenes;

  void keep_scenes(const ReplayArgs& a, ReplayOptions& opt) {
    render::parse_size("--size", a.size, &width, &height);
    const auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(1000.0 / a.fps)));
    opt.on_step = [this, every, from = a.from](const Session& s, const TickOutput& out) {
      if (out.tick >= from && (out.tick - from) % every == 0)
        scenes.push_back(render::scene_from(s, out, {}, width, height));
    };
  }
  void render(const ReplayArgs& a) const {
    render::FramesOptions fo;
    fo.dir = a.render_dir;
    fo.fps = a.fps;
    fo.width = width;
    fo.height = height;
    const render::FramesResult fr = render::render_frames(
        [&](int k, render::Scene& scene) {
          if (k >= static_cast<int>(scenes.size())) return false;
          scene = scenes[static_cast<std::size_t>(k)];
          return true;
        },
        fo);
    std::fprintf(stderr, "replay: rendered %d frames to %s (%s)\n", fr.frames, a.render_dir.c_str(), fr.note.c_str());
  }
};

// The hash check's verdict: every hash matched, or where the first one differed.
void print_hash_checks(const ReplayOutcome& r) {
  if (r.divergence)
    std::printf(
        "replay: DIVERGED: %llu of %llu state hashes differ; first at tick %llu (%s): recorded %s, "
        "replayed %s: %s\n",
        static_cast<unsigned long long>(r.mismatches), static_cast<unsigned long long>(r.hash_checks),
        static_cast<unsigned long long>(r.divergence->tick),
        r.divergence->last_match ? ("after the match at tick " + std::to_string(*r.divergence->last_match)).c_str()
                                 : "no earlier match",
        hex64(r.divergence->recorded_hash).c_str(), hex64(r.divergence->replayed_hash).c_str(),
        r.divergence->what.c_str());
  else
    std::printf("replay: all %llu recorded state hashes match\n", static_cast<unsigned long long>(r.hash_checks));
}

void print_text(const ReplayOutcome& r, const std::string& file) {
  const SessionConfig& cfg = r.config;
  if (r.counterfactual)
    std::printf(
        "replay: COUNTERFACTUAL: the inputs recorded with %s replayed through %s%s; hashes not checked\n",
        std::string(method_name(r.header.config.method)).c_str(), std::string(method_name(cfg.method)).c_str(),
        cfg.input == InputKind::ToolPose
            ? " (a tool-pose recording: the tool moves as recorded, only the wrench and what follows from it change)"
            : "");
  std::printf("replay: %s: pathway '%s', %s, seed %llu, device %s (%s): %llu of %llu ticks, %s\n", file.c_str(),
              cfg.pathway.name.c_str(), std::string(method_name(cfg.method)).c_str(),
              static_cast<unsigned long long>(cfg.seed), r.header.device.c_str(), input_kind_name(cfg.input),
              static_cast<unsigned long long>(r.run.ticks), static_cast<unsigned long long>(r.recorded_ticks),
              phase_name(r.run.phase));
  const Metrics& m = r.run.metrics;
  std::printf("replay: mean separation %.3f mm, contact %.1f %%, mean power %.3f mW, absorbed %.3f mJ\n",
              m.mean_separation_mm(), m.contact_percent(), m.mean_power_mW(), m.energy_absorbed_mJ);
  if (!r.counterfactual) print_hash_checks(r);
  std::printf("replay: final state hash %s\n", hex64(r.run.state_hash).c_str());
}

}  // namespace

void ReplayArgs::add_options(CLI::App& c) {
  c.add_option("file", file, "The replay file")->required();
  c.add_flag("--json", json,
             "Print one JSON object (the keys of `steadyhand run --json`, plus hash_checks, diverged, ...)");
  c.add_option("--until", until, "Stop after this many ticks");
  c.add_option("--method,-m", method, "Counterfactual: replay the inputs through this method (hashes not checked)");
  c.add_option("--render", render_dir,
               "Also render the replay off-screen (OSMesa) to PNG frames in this folder "
               "(and a video when ffmpeg is on the PATH)");
  c.add_option("--fps", fps, "--render: frames per second of simulated time")
      ->capture_default_str()
      ->check(real_range(0.0, 1000.0, true, false, ""));
  c.add_option("--size", size, "--render: frame size WIDTHxHEIGHT; --window: the window's size")->capture_default_str();
  c.add_option("--from", from, "--render: the first tick rendered; --window: the first tick shown")
      ->check(CLI::Validator(
          [](std::string& v) { return v.rfind('-', 0) == 0 ? "'" + v + "': a tick is a whole number >= 0" : ""; },
          "TICK"));
  c.add_flag("--window", window,
             "Play the recording in a window: Space pauses, Left/Right seek 1 s, [ ] halve/double the speed, "
             "the timeline seeks by click or drag, H lists the keys");
  c.add_flag("--paused", paused, "--window: start paused");
  c.add_option("--speed", speed, "--window: the speed, 1/16 to 16 times real time")
      ->capture_default_str()
      ->check(real_range(ReplayTransport::kMinSpeed, ReplayTransport::kMaxSpeed, false, false, ""));
  c.add_option("--ticks-per-frame", ticks_per_frame,
               "--window: each frame plays speed x N ticks and a seek completes in its frame (reproducible "
               "frames, for tests); 0: wall time")
      ->check(CLI::Range(0, 100000));
  c.add_option("--samples", samples, "--window: MSAA samples (0: auto)")->check(CLI::Range(0, 16));
  c.add_option("--frames", frames, "--window: quit after this many frames")->check(CLI::NonNegativeNumber);
  c.add_option("--seconds", seconds, "--window: quit after this much wall time, s")->check(CLI::NonNegativeNumber);
  c.add_option("--screenshot", screenshot, "--window: write the last frame to this PNG")->check(output_file());
  c.add_option("--keys", keys,
               "--window: keys pressed at given frames, FRAME:KEY,... (SDL key names: Space, Left, Right, [, ], "
               "Home, End, ...; click@F clicks the timeline at the fraction F)");
}

namespace {

// --window: the viewer, until it is closed.
int run_window(const ReplayArgs& a) {
  for (const auto& [set, name] :
       {std::pair{a.json, "--json"}, std::pair{!a.method.empty(), "--method"},
        std::pair{!a.render_dir.empty(), "--render"}, std::pair{a.until.has_value(), "--until"}})
    if (set) throw InputError(std::string("--window: plays the recording as recorded; ") + name + " is not for it");
  ReplayViewerOptions vo;
  vo.file = a.file;
  vo.from = a.from;
  vo.paused = a.paused;
  vo.speed = a.speed;
  render::parse_size("--size", a.size, &vo.settings.width, &vo.settings.height);
  vo.settings.samples = a.samples;
  vo.ticks_per_frame = a.ticks_per_frame;
  vo.frames = a.frames;
  vo.seconds = a.seconds;
  vo.screenshot = a.screenshot;
  vo.keys = a.keys;
  check_viewer_keys(a.keys);
  std::string why;
  if (!render::display_available(&why)) throw InputError("--window: no display (" + why + ")");
  ReplayViewer viewer(vo);
  const ReplayViewerResult r = viewer.run();
  std::printf(
      "replay: %ld frames; at tick %llu, %s at %s; %llu re-simulations from the start; %llu hash checks, "
      "%llu differ\n",
      r.frames, static_cast<unsigned long long>(r.tick), r.paused ? "paused" : "playing", speed_text(r.speed).c_str(),
      static_cast<unsigned long long>(r.restarts), static_cast<unsigned long long>(r.hash_checks),
      static_cast<unsigned long long>(r.mismatches));
  if (!a.screenshot.empty()) std::printf("replay: screenshot %s\n", a.screenshot.c_str());
  // As `replay` without a window: a cut-off or damaged file is played up to its damage, then said.
  if (!r.tail_message.empty()) {
    std::fflush(stdout);
    std::fprintf(stderr, "steadyhand: error: %s; played the %llu ticks before it\n", r.tail_message.c_str(),
                 static_cast<unsigned long long>(r.ticks));
    return 2;
  }
  return r.mismatches == 0 ? 0 : 1;
}

}  // namespace

int run(const ReplayArgs& a) {
  if (a.window) return run_window(a);
  for (const auto& [set, name] :
       {std::pair{a.paused, "--paused"}, std::pair{a.speed != 1.0, "--speed"},
        std::pair{a.ticks_per_frame > 0, "--ticks-per-frame"}, std::pair{a.frames > 0, "--frames"},
        std::pair{a.seconds > 0, "--seconds"}, std::pair{!a.screenshot.empty(), "--screenshot"},
        std::pair{!a.keys.empty(), "--keys"}, std::pair{a.samples > 0, "--samples"}})
    if (set) throw InputError(std::string(name) + ": needs --window");
  if (a.from > 0 && a.render_dir.empty()) throw InputError("--from: needs --render or --window");
  ReplaySource source = ReplaySource::open(a.file);
  ReplayOptions opt;
  ReplayFrames frames;
  if (!a.render_dir.empty()) frames.keep_scenes(a, opt);
  if (!a.method.empty()) opt.method = method_option(a.method);
  opt.until = a.until;
  Progress progress;
  opt.progress = [&progress](std::uint64_t d, std::uint64_t t) { progress(d, t); };
  const ReplayOutcome r = replay_session(std::move(source), a.file, opt);
  progress.finish();
  // A first tick past the ticks replayed would render nothing: said, not an empty folder.
  if (!a.render_dir.empty() && a.from > 0 && frames.scenes.empty())
    throw InputError("--from " + std::to_string(a.from) + ": past the last tick replayed (" +
                     std::to_string(r.run.ticks == 0 ? 0 : r.run.ticks - 1) + ") of " + a.file);
  if (!a.render_dir.empty()) frames.render(a);
  if (a.json)
    std::printf("%s\n", replay_json(r).c_str());
  else
    print_text(r, a.file);
  std::fflush(stdout);
  if (!r.complete) {
    std::fprintf(stderr,
                 "steadyhand: error: %s; replayed the %llu ticks before it (`steadyhand repair %s` "
                 "writes them to %s.repaired as a valid file)\n",
                 r.tail_message.c_str(), static_cast<unsigned long long>(r.recorded_ticks), a.file.c_str(),
                 a.file.c_str());
    return 2;
  }
  if (r.divergence) return 1;
  // Every hash matched, yet the summary record claims another run: the file's own lie.
  if (!r.summary_difference.empty()) {
    std::fprintf(stderr, "steadyhand: error: %s: the summary record differs from the re-simulation: %s\n",
                 a.file.c_str(), r.summary_difference.c_str());
    return 2;
  }
  return 0;
}

}  // namespace sh
