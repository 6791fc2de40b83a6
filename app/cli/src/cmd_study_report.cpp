// `steadyhand study-report DIR... --out DIR`: the report from any set of recordings.
#include "steadyhand/cli/cmd_study_report.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/cli/report_files.hpp"
#include "steadyhand/study/report.hpp"
#include "steadyhand/study/report_inputs.hpp"
#include "steadyhand/study/study_run.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace sh {

namespace fs = std::filesystem;

void StudyReportArgs::add_options(CLI::App& c) {
  c.add_option("inputs", inputs, "Recordings, or folders searched for them (sessions, a study's runs/)")->required();
  c.add_option("--out", out, "Output folder")->required();
  c.add_flag("--verify", verify, "Re-simulate every run and check its hashes (slower)");
  c.add_flag("--force", force,
             "Write the report into another study's or session's folder (over its runs.csv, summary.json, report.md)");
  c.add_option("--jobs,-j", jobs, "Worker threads for --verify and cut-off runs (default: all cores)")
      ->check(CLI::Range(0, 256));
}

// The report's folder: made if missing, never a file; not another study's or session's folder
// (it holds study.json or manifest.json) unless --force, or unless an input lies inside it, as
// when a study's report is rebuilt from its own runs/.
void check_out(const StudyReportArgs& a) {
  const std::string head = "--out: '" + a.out + "'";
  if (a.out.empty()) throw InputError("--out: '' is not a folder name");
  std::error_code ec;
  const fs::file_status st = fs::status(a.out, ec);
  if (fs::exists(st) && !fs::is_directory(st)) throw InputError(head + " exists and is not a folder");
  if (fs::is_directory(st) && !a.force) {
    const bool holds_an_input =
        std::any_of(a.inputs.begin(), a.inputs.end(), [&](const std::string& in) { return folder_holds(a.out, in); });
    for (const char* own : {"study.json", "manifest.json"})
      if (!holds_an_input && fs::exists(fs::path(a.out) / own, ec))
        throw InputError(head + " holds " + own + ", another study's or session's: write the report elsewhere, or " +
                         "pass --force to replace its runs.csv, summary.json and report.md");
  }
  fs::create_directories(a.out, ec);
  if (ec) throw InputError(head + ": cannot make the folder: " + ec.message());
}

int run(const StudyReportArgs& a) {
  check_out(a);
  ReportInputOptions o;
  o.relative_to = a.out, o.verify = a.verify, o.jobs = a.jobs;
  o.on_difference = [](const std::string& problem) { std::fprintf(stderr, "study-report: %s\n", problem.c_str()); };
  const ReportInputs in = read_report_inputs(a.inputs, o);
  for (const ExcludedFile& e : in.excluded)
    std::fprintf(stderr, "study-report: left out %s: %s\n", e.file.c_str(), e.reason.c_str());
  // The wire-motion table from the counted runs' wires, the first of each pathway's in canonical
  // order (a study's: participant S1's, as the study itself measures them).
  std::vector<SessionConfig> wires;
  for (const ReportRun& r : in.runs)
    if (counts_in_statistics(r)) wires.push_back(in.configs.at(r.result.replay));
  write_report_files(in.runs, a.out, wire_motion_rows(wires, a.jobs), in.excluded, in.answers);
  std::size_t counted = 0;
  for (const ReportRun& r : in.runs) counted += counts_in_statistics(r);
  const std::string left =
      in.excluded.empty() ? "" : ", " + std::to_string(in.excluded.size()) + " left out (report.md says why)";
  std::printf(
      "study-report: %zu recordings (%zu in the statistics)%s%s -> %s/{runs.csv,summary.json,report.md,"
      "separation.png,contact.png}\n",
      in.recordings, counted, left.c_str(), a.verify ? ", every one re-simulated and its hashes checked" : "",
      a.out.c_str());
  return 0;
}

}  // namespace sh
