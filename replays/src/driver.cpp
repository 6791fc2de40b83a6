#include "steadyhand/replays/driver.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/engine/run_loop.hpp"

#include <memory>
#include <stdexcept>

namespace sh {

namespace {

std::string vec_text(const Vec3& v) {
  return "(" + format_double(v.x()) + ", " + format_double(v.y()) + ", " + format_double(v.z()) + ")";
}

// Which of the keyframe's readable parts differ from the replayed tick, bit for bit.
std::string differences(const Keyframe& k, const TickOutput& o) {
  std::string s;
  const auto add = [&s](const std::string& part) { s += (s.empty() ? "" : "; ") + part; };
  if (k.tool_p != o.tool.p) add("tool position recorded " + vec_text(k.tool_p) + " replayed " + vec_text(o.tool.p));
  if (k.force != o.wrench.force)
    add("force recorded " + vec_text(k.force) + " N replayed " + vec_text(o.wrench.force) + " N");
  if (k.torque != o.wrench.torque)
    add("torque recorded " + vec_text(k.torque) + " N*mm replayed " + vec_text(o.wrench.torque) + " N*mm");
  if (k.separation_mm != o.contact.separation)
    add("separation recorded " + format_double(k.separation_mm) + " mm replayed " +
        format_double(o.contact.separation) + " mm");
  if (k.phase != o.phase)
    add(std::string("phase recorded ") + phase_name(k.phase) + " replayed " + phase_name(o.phase));
  if (s.empty())
    s = "tool position, wrench, separation and phase agree: the difference is in the internal state "
        "(constraint, wire walk or metrics)";
  return s;
}

}  // namespace

ReplayOutcome replay_session(std::string_view bytes, const std::string& name, const ReplayOptions& opt) {
  return replay_session(ReplaySource::memory(bytes), name, opt);
}

ReplayOutcome replay_session(ReplaySource source, const std::string& name, const ReplayOptions& opt) {
  ReplayReader reader(std::move(source), name);
  ReplayOutcome r;
  r.header = reader.header();
  r.config = r.header.config;
  if (opt.method) {
    r.counterfactual = true;
    r.config.method = *opt.method;
  }
  std::unique_ptr<Session> session;
  try {
    session = std::make_unique<Session>(r.config);
  } catch (const InputError& e) {
    throw InputError(name, std::string("the recorded configuration is rejected: ") + e.what());
  }
  const std::uint64_t limit = opt.until.value_or(kNoTickLimit);
  std::optional<std::uint64_t> last_match;
  DecodedChunk chunk;
  ReplayChunkInfo info;
  bool have_chunk = false;  // a chunk is read and its progress not yet reported
  std::size_t next_input = 0, next_keyframe = 0;
  // Without callbacks nobody looks at a tick's hash but at the keyframes.
  const bool hash_keyframes_only = !opt.on_tick && !opt.on_step;
  session->set_hash_interval(hash_keyframes_only ? 0 : 1);
  const auto report_progress = [&] {
    if (have_chunk && opt.progress) opt.progress(info.offset + info.size, reader.size());
    have_chunk = false;
  };
  // The recorded inputs, chunk by chunk; a chunk's progress is reported once its ticks are stepped.
  const auto next = [&](const Session&, TickInput& in) {
    while (next_input == chunk.inputs.size()) {
      report_progress();
      if (!reader.next(chunk, &info)) return false;
      have_chunk = true;
      next_input = next_keyframe = 0;
    }
    in = chunk.inputs[next_input++];
    return true;
  };
  // Every tick to the callbacks; the keyframes' states compared with the re-simulated one.
  const auto after = [&](const TickInput& in, const TickOutput& out) {
    if (opt.on_tick) opt.on_tick(in, out);
    if (opt.on_step) opt.on_step(*session, out);
    if (next_keyframe < chunk.keyframes.size() && chunk.keyframes[next_keyframe].tick == out.tick) {
      const Keyframe& kf = chunk.keyframes[next_keyframe++];
      if (r.counterfactual) return true;
      ++r.hash_checks;
      const std::uint64_t hash = session->state_hash();
      if (kf.state_hash == hash) {
        if (!r.divergence) last_match = out.tick;
        return true;
      }
      ++r.mismatches;
      if (!r.divergence)
        r.divergence =
            ReplayDivergence{out.tick, last_match, kf.state_hash, hash, differences(kf, out), info.offset, info.index};
    }
    return true;
  };
  RunLoop loop(*session);
  r.run = loop.run(next, after, {.max_ticks = limit, .at_finish = false});
  report_progress();
  // Read to the end even after --until, so that the tail (and its message) is about the whole file.
  while (reader.next(chunk, nullptr)) {
  }
  r.tail = reader.tail();
  r.complete = reader.complete();
  r.tail_message = reader.tail_message();
  r.recorded_ticks = r.tail.ticks;
  r.summary = reader.summary();
  // The summary the file claims against what its inputs give, when the whole file was stepped
  // through its own method.
  if (r.summary && r.complete && !r.counterfactual && r.run.ticks == r.recorded_ticks)
    r.summary_difference = run_summary_difference(*r.summary, run_summary(r.run));
  return r;
}

}  // namespace sh
