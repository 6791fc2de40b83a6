// `steadyhand repair`: rewrite a cut-off or damaged recording as a valid file holding its longest
// valid prefix.
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/replays/reader.hpp"

#include <cstdio>

namespace sh {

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
  // Header and chunks are copied byte for byte: they were checked; only the footer is new.
  AtomicFile f(target);
  f.write(std::string_view(bytes).substr(0, t.has_footer ? t.valid_end - kReplayRecordHeaderSize : t.valid_end));
  f.write(encode_footer(t.chunks, t.ticks, t.last_hash));
  f.commit();
  const std::uint64_t dropped = bytes.size() - (t.has_footer ? t.valid_end : t.valid_end);
  std::printf("repair: %s -> %s: kept %u chunks (%llu ticks), dropped %llu bytes%s%s\n", a.file.c_str(), target.c_str(),
              t.chunks, static_cast<unsigned long long>(t.ticks), static_cast<unsigned long long>(dropped),
              t.problem.empty() ? "" : " after: ", t.problem.c_str());
  return 0;
}

}  // namespace sh
