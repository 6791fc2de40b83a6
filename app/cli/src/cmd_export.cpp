// `steadyhand export`: a recording re-simulated into a per-tick CSV for other tools.
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/replays/driver.hpp"

#include <cstdio>

namespace sh {

/// The header of `steadyhand export --csv`.
inline constexpr const char* kExportCsvHeader =
    "tick,t_s,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz,fx,fy,fz,mx,my,mz,separation_mm,contact,power_mW";

void add_export_command(CLI::App& app, CommandList& out) {
  struct Opts {
    std::string file;
    std::string csv;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "export", "Re-simulate a recording and write one CSV row per tick: time (s), tool pose and target pose "
                "(mm, unit quaternion w,x,y,z), wrench (N, N*mm), separation (mm), contact (0/1), power (mW). "
                "Written atomically; a cut-off file exports its valid part and exits 2.");
  c->add_option("file", o->file, "The replay file")->required();
  c->add_option("--csv", o->csv, "The CSV file to write")->required();
  out.push_back({c, [o] {
                   const std::string bytes = read_file_bytes(o->file);
                   AtomicFile f(o->csv);
                   std::string buf = std::string(kExportCsvHeader) + "\n";
                   double dt = 0.001;
                   ReplayOptions opt;
                   opt.on_tick = [&](const TickInput&, const TickOutput& t) {
                     const auto num = [&buf](double v) {
                       append_double(buf, v);
                       buf += ',';
                     };
                     buf += std::to_string(t.tick);
                     buf += ',';
                     num(static_cast<double>(t.tick) * dt);
                     for (const Pose* p : {&t.tool, &t.target}) {
                       num(p->p.x()), num(p->p.y()), num(p->p.z());
                       num(p->q.w()), num(p->q.x()), num(p->q.y()), num(p->q.z());
                     }
                     for (int k = 0; k < 3; ++k) num(t.wrench.force[k]);
                     for (int k = 0; k < 3; ++k) num(t.wrench.torque[k]);
                     num(t.contact.separation);
                     buf += t.contact.contact ? "1," : "0,";
                     append_double(buf, t.power_mW);
                     buf += '\n';
                     if (buf.size() > (1U << 20)) {
                       f.write(buf);
                       buf.clear();
                     }
                   };
                   // dt comes from the recorded configuration: read the header first.
                   dt = ReplayReader(bytes, o->file).header().config.params.dt;
                   const ReplayOutcome r = replay_session(bytes, o->file, opt);
                   f.write(buf);
                   f.commit();
                   std::printf("export: %llu ticks -> %s\n", static_cast<unsigned long long>(r.ticks), o->csv.c_str());
                   if (!r.complete) {
                     std::fflush(stdout);
                     std::fprintf(stderr, "steadyhand: error: %s; exported the %llu ticks before it\n", r.tail_message.c_str(),
                                  static_cast<unsigned long long>(r.ticks));
                     return 2;
                   }
                   return 0;
                 }});
}

}  // namespace sh
