// `steadyhand info`: what a replay file holds, without re-simulating it.
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/engine/headless_run.hpp"
#include "steadyhand/replays/reader.hpp"

#include <cstdio>

namespace sh {

void InfoArgs::add_options(CLI::App& c) { c.add_option("file", file, "The replay file")->required(); }

int run(const InfoArgs& a) {
  const std::string bytes = read_file_bytes(a.file);
  ReplayReader r(bytes, a.file);
  DecodedChunk d;
  std::uint64_t keyframes = 0;
  while (r.next(d)) keyframes += d.keyframes.size();
  const ReplayHeader& h = r.header();
  const SessionConfig& cfg = h.config;
  const ReplayTail& t = r.tail();
  const double dt = cfg.params.dt;
  std::printf("file:        %s (%zu bytes)\n", a.file.c_str(), bytes.size());
  std::printf("format:      steadyhand replay version %u, recorded by steadyhand %s\n",
              static_cast<unsigned>(kReplayFormatVersion), h.program_version.c_str());
  std::printf("device:      %s (%s)\n", h.device.c_str(), input_kind_name(cfg.input));
  std::printf("session:     pathway '%s' (%zu control points), %s, theta %s rad, seed %llu\n", cfg.pathway.name.c_str(),
              cfg.pathway.points.size(), std::string(method_name(cfg.method)).c_str(),
              format_double(cfg.params.theta).c_str(), static_cast<unsigned long long>(cfg.seed));
  std::printf("duration:    %llu ticks = %s s at dt %s s\n", static_cast<unsigned long long>(t.ticks),
              format_double(static_cast<double>(t.ticks) * dt).c_str(), format_double(dt).c_str());
  std::printf("chunks:      %u (up to %u ticks each), %llu keyframes (every %u ticks and at each chunk end)\n",
              t.chunks, h.ticks_per_chunk, static_cast<unsigned long long>(keyframes), h.keyframe_interval);
  std::printf("header:      %llu bytes\n", static_cast<unsigned long long>(r.header_end()));
  if (t.has_footer)
    std::printf("footer:      %llu ticks, final state hash %s\n", static_cast<unsigned long long>(t.footer.tick_count),
                hex64(t.footer.final_hash).c_str());
  else
    std::printf("footer:      none\n");
  if (r.complete()) {
    std::printf("status:      complete\n");
    return 0;
  }
  std::printf("status:      %s\n", t.problem.empty() ? "cut off (no footer)" : "damaged tail");
  std::fflush(stdout);
  std::fprintf(stderr, "steadyhand: error: %s\n", r.tail_message().c_str());
  return 2;
}

}  // namespace sh
