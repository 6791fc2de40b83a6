// `steadyhand export`: a recording re-simulated into a per-tick CSV for other tools.
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/replays/driver.hpp"

#include <cstdio>

namespace sh {

/// The header of `steadyhand export --csv`.
inline constexpr const char* kExportCsvHeader =
    "tick,t_s,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz,fx,fy,fz,mx,my,mz,separation_mm,contact,power_mW";

namespace {

// Appends one tick's CSV row (kExportCsvHeader's columns) to `buf`.
void append_row(std::string& buf, const TickOutput& t, double dt) {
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
}

}  // namespace

void ExportArgs::add_options(CLI::App& c) {
  c.add_option("file", file, "The replay file")->required();
  c.add_option("--csv", csv, "The CSV file to write")->required()->check(output_file());
}

int run(const ExportArgs& a) {
  const std::string bytes = read_file_bytes(a.file);
  AtomicFile f(a.csv);
  std::string buf = std::string(kExportCsvHeader) + "\n";
  // dt comes from the recorded configuration: read the header first.
  const double dt = ReplayReader(bytes, a.file).header().config.params.dt;
  ReplayOptions opt;
  opt.on_tick = [&](const TickInput&, const TickOutput& t) {
    append_row(buf, t, dt);
    if (buf.size() > (1U << 20)) {
      f.write(buf);
      buf.clear();
    }
  };
  const ReplayOutcome r = replay_session(bytes, a.file, opt);
  f.write(buf);
  f.commit();
  std::printf("export: %llu ticks -> %s\n", static_cast<unsigned long long>(r.ticks), a.csv.c_str());
  if (!r.complete) {
    std::fflush(stdout);
    std::fprintf(stderr, "steadyhand: error: %s; exported the %llu ticks before it\n", r.tail_message.c_str(),
                 static_cast<unsigned long long>(r.ticks));
    return 2;
  }
  return 0;
}

}  // namespace sh
