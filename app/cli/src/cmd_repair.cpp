// `steadyhand repair`: rewrite a cut-off or damaged recording as a valid file holding its longest
// valid prefix.
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/reader.hpp"

#include <cstdio>

namespace sh {

void add_repair_command(CLI::App& app, CommandList& out) {
  struct Opts {
    std::string file;
    std::string out;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "repair", "Rewrite a cut-off or damaged replay file (e.g. a FILE.partial left by a crash) as a valid file: "
                "its header, every valid chunk and a footer. The new file is written under a temporary name and "
                "renamed only when complete, so the original survives any failure.");
  c->add_option("file", o->file, "The replay file")->required();
  c->add_option("--out,-o", o->out, "Write the repaired file here (default: replace FILE)");
  out.push_back({c, [o] {
                   const std::string bytes = read_file_bytes(o->file);
                   ReplayReader r(bytes, o->file);
                   DecodedChunk d;
                   while (r.next(d)) {
                   }
                   const ReplayTail& t = r.tail();
                   const std::string target = o->out.empty() ? o->file : o->out;
                   if (r.complete() && target == o->file) {
                     std::printf("repair: %s is already complete (%u chunks, %llu ticks): nothing to do\n", o->file.c_str(),
                                 t.chunks, static_cast<unsigned long long>(t.ticks));
                     return 0;
                   }
                   // Header and chunks are copied byte for byte: they were checked; only the footer is new.
                   AtomicFile f(target);
                   f.write(std::string_view(bytes).substr(0, t.has_footer ? t.valid_end - kReplayRecordHeaderSize : t.valid_end));
                   f.write(encode_footer(t.chunks, t.ticks, t.last_hash));
                   f.commit();
                   const std::uint64_t dropped = bytes.size() - (t.has_footer ? t.valid_end : t.valid_end);
                   std::printf("repair: %s -> %s: kept %u chunks (%llu ticks), dropped %llu bytes%s%s\n", o->file.c_str(),
                               target.c_str(), t.chunks, static_cast<unsigned long long>(t.ticks),
                               static_cast<unsigned long long>(dropped), t.problem.empty() ? "" : " after: ",
                               t.problem.c_str());
                   return 0;
                 }});
}

}  // namespace sh
