// `steadyhand repair`: rewrite a cut-off or damaged recording as a valid file holding its longest
// valid prefix.
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/reader.hpp"

#include <cstdio>

namespace sh {

namespace {

// A cut-off version-2 file has no summary: its metrics come from re-simulating the valid chunks.
// The summary record and the footer that end the repaired file.
std::string recomputed_tail(const std::string& bytes, const std::string& name, const ReplayTail& t) {
  const ReplayOutcome o = replay_session(bytes, name);
  RunSummary s = run_summary(o.metrics, o.phase, o.ticks);
  s.recomputed = true;
  std::printf("repair: %s: no footer: the run was cut off; metrics recomputed by re-simulation (%s after %llu ticks)\n",
              name.c_str(), s.phase.c_str(), static_cast<unsigned long long>(s.ticks));
  if (o.divergence)
    std::printf("repair: %s: warning: the re-simulation diverges from the recording at tick %llu: %s\n", name.c_str(),
                static_cast<unsigned long long>(o.divergence->tick), o.divergence->what.c_str());
  const std::string summary = encode_summary_record(t.chunks, t.ticks, run_summary_json(s));
  return summary + encode_footer(t.chunks, t.ticks, t.last_hash, summary.size());
}

}  // namespace

void RepairArgs::add_options(CLI::App& c) {
  c.add_option("file", file, "The replay file")->required();
  c.add_option("--out,-o", out, "Write the repaired file here (default: replace FILE)");
}

int run(const RepairArgs& a) {
  const std::string bytes = read_file_bytes(a.file);
  ReplayReader r(bytes, a.file);
  DecodedChunk d;
  while (r.next(d)) {
  }
  const ReplayTail& t = r.tail();
  const std::string target = a.out.empty() ? a.file : a.out;
  if (r.complete() && target == a.file) {
    std::printf("repair: %s is already complete (%u chunks, %llu ticks): nothing to do\n", a.file.c_str(), t.chunks,
                static_cast<unsigned long long>(t.ticks));
    return 0;
  }
  // Header and chunks are copied byte for byte: they were checked. A valid footer (and the
  // summary before it) is kept; otherwise the footer, and in version 2 the summary, are new.
  std::string tail;
  if (!t.has_footer)
    tail = r.header().format_version >= 2 ? recomputed_tail(bytes, a.file, t)
                                          : encode_footer(t.chunks, t.ticks, t.last_hash);
  AtomicFile f(target);
  f.write(std::string_view(bytes).substr(0, t.has_footer ? t.valid_end : t.chunks_end));
  f.write(tail);
  f.commit();
  const std::uint64_t dropped = bytes.size() - (t.has_footer ? t.valid_end : t.chunks_end);
  std::printf("repair: %s -> %s: kept %u chunks (%llu ticks), dropped %llu bytes%s%s\n", a.file.c_str(), target.c_str(),
              t.chunks, static_cast<unsigned long long>(t.ticks), static_cast<unsigned long long>(dropped),
              t.problem.empty() ? "" : " after: ", t.problem.c_str());
  return 0;
}

}  // namespace sh
