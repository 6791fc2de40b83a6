// `steadyhand experiment` and `steadyhand study-report` through the real binary: the paper's
// protocol as a dry run, a session killed during a run and resumed, the refusals, and the report
// of a simulated study rebuilt from its recordings byte for byte.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "support/paths.hpp"

#include "steadyhand/study/answers_file.hpp"
#include "steadyhand/study/report.hpp"
#include "steadyhand/study/session_manifest.hpp"
#include "support/run_binary.hpp"
#include "support/slurp.hpp"
#include "support/temp_dir.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

// In the namespace of the test support (run, shell, slurp, one_line_error, TempDir).
namespace sh::test {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

void spit(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

using Dir = TempDir;

// The shipped paper protocol with short time-outs (2 s practice, 3 s test runs), so that the 33
// runs of a dry run take seconds. Everything else is the paper's.
fs::path short_paper_protocol(const fs::path& dir) {
  std::string t = slurp(fs::path(sh::test::source_dir()) / "assets/protocols/paper.toml");
  t = std::regex_replace(t, std::regex("timeout_s = 60\\.0"), "timeout_s = 2.0");
  t = std::regex_replace(t, std::regex("timeout_s = 180\\.0"), "timeout_s = 3.0");
  const fs::path p = dir / "paper-short.toml";
  spit(p, t);
  return p;
}

nlohmann::json manifest(const fs::path& session) { return nlohmann::json::parse(slurp(session / "manifest.json")); }

std::string experiment(const fs::path& protocol, const fs::path& out, const std::string& extra) {
  return "experiment --protocol " + protocol.string() + " --participant-id P03 --out " + out.string() + " " + extra;
}

// The test block's drawn order: (pathway, method) of each original test run, in order.
std::vector<std::string> test_order(const nlohmann::json& m) {
  std::vector<std::string> o;
  for (const auto& r : m["runs"])
    if (r["block"] == "test" && r["rerun_of"] == 0)
      o.push_back(r["pathway"].get<std::string>() + "/" + r["method"].get<std::string>());
  return o;
}

TEST(ExperimentCommand, ThePaperProtocolRunsAsADryRunAndItsReportHasSixRunsPerMethod) {
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const Output o = run(experiment(protocol, d.path / "sessions", "--enrolment 3 --dry-run"));
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("session complete"));
  const fs::path session = d.path / "sessions" / "paper" / "P03";
  const nlohmann::json m = manifest(session);
  EXPECT_EQ(m["participant_id"], "P03");
  EXPECT_EQ(m["enrolment"], 3);
  EXPECT_TRUE(m["dry_run"].get<bool>());
  EXPECT_TRUE(fs::exists(session / "DRY-RUN"));
  // The manifest lists every run: 3 practice runs and the 30 test runs, each finished and recorded.
  int training = 0, test = 0;
  for (const auto& r : m["runs"]) {
    (r["block"] == "training" ? training : test) += 1;
    EXPECT_EQ(r["status"], "finished") << r.dump();
    EXPECT_FALSE(r["utc_start"].get<std::string>().empty());
    const fs::path rec = session / r["recording"].get<std::string>();
    ASSERT_TRUE(fs::exists(rec)) << rec;
    // info on each recording shows the participant.
    const Output info = run("info " + rec.string());
    EXPECT_EQ(info.code, 0) << info.text;
    EXPECT_THAT(info.text, HasSubstr("P03")) << rec;
    // What the manifest says of it, and the protocol's rule (a dry run has no loop timing to judge).
    EXPECT_THAT(info.text, HasSubstr("session:     finished; rule (max missed 0.02 %, lateness p99 500 us, 2 re-runs a "
                                     "cell, then degraded): not judged"))
        << rec;
  }
  EXPECT_EQ(training, 3);
  EXPECT_EQ(test, 30);
  EXPECT_EQ(test_order(m).size(), 30u);
  // The paper's forms, answered from the seed: the consent, the information step, a TLX a test run.
  const std::vector<sh::AnswerRecord> answers = parse_answers(slurp(session / "answers.jsonl"), "answers");
  ASSERT_EQ(answers.size(), 1u + 1u + 30u);
  EXPECT_EQ(answers[0].answer("consent")->text, "accepted");
  EXPECT_EQ(answers[1].answers.size(), 4u);
  EXPECT_EQ(answers[2].after, "test-01");
  EXPECT_EQ(answers[2].answers.size(), 6u);
  // The report over the folder: Table II with 6 runs per method; the practice runs listed apart.
  const Output rep = run("study-report " + session.string() + " --out " + (d.path / "report").string());
  ASSERT_EQ(rep.code, 0) << rep.text;
  const nlohmann::json summary = nlohmann::json::parse(slurp(d.path / "report" / "summary.json"));
  for (const char* method : {"UC", "DFC3T", "DFC3R", "FC6", "DFC6"}) EXPECT_EQ(summary["methods"][method]["n"], 6);
  const std::string md = slurp(d.path / "report" / "report.md");
  EXPECT_THAT(md, HasSubstr("## Table II"));
  EXPECT_THAT(md, HasSubstr("1 participant × 6 pathways × 5 methods = 30 runs in the statistics: 30 dry-run"));
  EXPECT_THAT(md, HasSubstr("| P03 (dry run) | training | 1 | practice arc | UC | practice |"));
}

// The operator's terminal: into a file it is written a line at a time (SIGKILL after test run 3
// leaves whole lines, test run 2's among them), it names no method (a terminal may be in the
// participant's view) unless --operator-unblinded; and the loop options of `play` are taken.
TEST(ExperimentCommand, TheTerminalIsLineBufferedAndNamesNoMethodUnlessUnblinded) {
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const fs::path log = d.path / "operator.log";
  const std::regex method_word("\\b(UC|DFC3T|DFC3R|FC6|DFC6|DFC6C)\\b");
  const std::string cmd = "STEADYHAND_FAILPOINT=kill:test:3:end " + std::string(sh::test::binary_path()) + " " +
                          experiment(protocol, d.path / "sessions", "--enrolment 1 --dry-run --spin-us 20 --no-fifo") +
                          " >" + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 128 + 9)) << status;
  const std::string text = slurp(log);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << text;
  // One record a run's end, whole: where it is, the run, its pathway, its status, the loop, what next.
  EXPECT_TRUE(
      std::regex_search(text, std::regex("\nexperiment: run 5/33 · test run 2 of 30 · pathway [1-6]: finished · "
                                         "loop not timed · next: tlx questionnaire, test run 3 of 30 · "
                                         "pathway [1-6]\n")))
      << text;
  EXPECT_FALSE(std::regex_search(text, method_word)) << text;
  const Output o = run(experiment(protocol, d.path / "sessions", "--resume --dry-run --operator-unblinded"));
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_TRUE(
      std::regex_search(o.text, std::regex("test run 4 of 30 · pathway [1-6] · (UC|DFC3T|DFC3R|FC6|DFC6): finished")))
      << o.text;
  EXPECT_NE(run(experiment(protocol, d.path / "s2", "--enrolment 1 --dry-run --spin-us -3")).code, 0);
}

TEST(ExperimentCommand, AKilledSessionResumesInItsDrawnOrderAndKeepsTheCutOffRun) {
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const fs::path session = d.path / "sessions" / "paper" / "P03";
  // SIGKILL during test run 8, at its tick 1500, once its first chunk is on disk.
  const std::string cmd = "STEADYHAND_FAILPOINT=kill:test:8:1500 " + std::string(sh::test::binary_path()) + " " +
                          experiment(protocol, d.path / "sessions", "--enrolment 5 --dry-run") + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 128 + 9)) << status;
  const nlohmann::json before = manifest(session);
  std::map<std::string, std::string> finished;  // recording → bytes
  for (const auto& r : before["runs"]) {
    if (r["status"] == "finished") finished[r["recording"]] = slurp(session / r["recording"].get<std::string>());
    if (r["block"] == "test" && r["index"] == 8) {
      EXPECT_EQ(r["status"], "running");
    }
  }
  EXPECT_EQ(finished.size(), 3u + 7u);
  ASSERT_TRUE(fs::exists(session / "test-08.shreplay.partial"));
  const std::string cut = slurp(session / "test-08.shreplay.partial");
  // Reported before the resume: the run the manifest calls running, as it says.
  const Output early = run("study-report " + session.string() + " --out " + (d.path / "early").string());
  ASSERT_EQ(early.code, 0) << early.text;
  EXPECT_THAT(slurp(d.path / "early" / "report.md"), HasSubstr("| running |"));

  const Output o = run(experiment(protocol, d.path / "sessions", "--resume --dry-run"));
  ASSERT_EQ(o.code, 0) << o.text;
  const nlohmann::json after = manifest(session);
  EXPECT_EQ(test_order(after), test_order(before));
  int valid_tests = 0;
  for (const auto& r : after["runs"]) {
    if (r["block"] == "test" && r["status"] == "finished") ++valid_tests;
    if (r["block"] == "test" && r["index"] == 8) {
      EXPECT_EQ(r["status"], "cut-off");
      EXPECT_EQ(r["recording"], "test-08.shreplay.partial");
    }
  }
  EXPECT_EQ(valid_tests, 30);
  const auto& last = after["runs"].back();
  EXPECT_EQ(last["index"], 31);
  EXPECT_EQ(last["rerun_of"], 8);
  EXPECT_EQ(last["status"], "finished");
  // Nothing finished was lost or rewritten, and the cut-off recording is as it was.
  for (const auto& [name, bytes] : finished) EXPECT_EQ(slurp(session / name), bytes) << name;
  EXPECT_EQ(slurp(session / "test-08.shreplay.partial"), cut);
  // The report lists the cut-off run and counts 30.
  const Output rep = run("study-report " + session.string() + " --out " + (d.path / "report").string());
  ASSERT_EQ(rep.code, 0) << rep.text;
  EXPECT_THAT(slurp(d.path / "report" / "report.md"), HasSubstr("| cut-off |"));
  EXPECT_THAT(rep.text, HasSubstr("(30 in the statistics)"));
}

TEST(ExperimentCommand, RefusesWhatCouldMixOrLoseASession) {
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const fs::path sessions = d.path / "sessions";
  EXPECT_TRUE(one_line_error(
      run("experiment --protocol " + protocol.string() + " --participant-id ../P03 --out x --enrolment 1 --dry-run"),
      "--participant-id '../P03'"));
  EXPECT_TRUE(one_line_error(run(experiment(protocol, sessions, "--dry-run")), "--enrolment: required"));
  EXPECT_TRUE(
      one_line_error(run(experiment(protocol, sessions, "--enrolment 1 --dry-run --device mouse")), "--dry-run"));
  EXPECT_TRUE(one_line_error(
      shell("env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER " + std::string(sh::test::binary_path()) + " " +
            experiment(protocol, sessions, "--enrolment 1")),
      "no display"));
  EXPECT_FALSE(fs::exists(sessions / "paper" / "P03"));
  ASSERT_EQ(run(experiment(protocol, sessions, "--enrolment 1 --dry-run")).code, 0);
  EXPECT_TRUE(one_line_error(run(experiment(protocol, sessions, "--enrolment 1 --dry-run")), "add --resume"));
  // Another participant's session in the folder.
  fs::copy(sessions / "paper" / "P03", sessions / "paper" / "P04", fs::copy_options::recursive);
  EXPECT_TRUE(one_line_error(run("experiment --protocol " + protocol.string() + " --participant-id P04 --out " +
                                 sessions.string() + " --resume --dry-run"),
                             "holds participant P03's session"));
  // A changed protocol.
  spit(protocol, slurp(protocol) + "\n# changed\n");
  EXPECT_TRUE(one_line_error(run(experiment(protocol, sessions, "--resume --dry-run")), "refusing to resume"));
}

// A whole dry run of the short paper protocol for P03, enrolment 5: its session folder.
fs::path complete_session(const Dir& d, const fs::path& protocol) {
  const Output o = run(experiment(protocol, d.path / "sessions", "--enrolment 5 --dry-run"));
  EXPECT_EQ(o.code, 0) << o.text;
  return d.path / "sessions" / "paper" / "P03";
}

void save_manifest(const fs::path& session, const nlohmann::json& m) { spit(session / "manifest.json", m.dump(2)); }

int valid_test_runs(const nlohmann::json& m) {
  int n = 0;
  for (const auto& r : m["runs"]) n += r["block"] == "test" && r["status"] == "finished";
  return n;
}

TEST(ExperimentCommand, ARunWhoseRecordingWasCompleteWhenKilledIsFinishedNotRunAgain) {
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const fs::path session = complete_session(d, protocol);
  // The manifest as a kill between the last run's rename and its save leaves it: still running.
  nlohmann::json m = manifest(session);
  m["runs"].back()["status"] = "running";
  save_manifest(session, m);
  const std::string last = m["runs"].back()["recording"];
  const std::string bytes = slurp(session / last);
  ASSERT_EQ(run(experiment(protocol, d.path / "sessions", "--resume --dry-run")).code, 0);
  const nlohmann::json after = manifest(session);
  EXPECT_EQ(after["runs"].size(), 33u);  // not run again
  EXPECT_EQ(after["runs"].back()["status"], "finished");
  EXPECT_EQ(valid_test_runs(after), 30);
  EXPECT_EQ(slurp(session / last), bytes);
  const Output rep = run("study-report " + session.string() + " --out " + (d.path / "report").string());
  ASSERT_EQ(rep.code, 0) << rep.text;
  EXPECT_THAT(rep.text, HasSubstr("(30 in the statistics)"));

  // The same through the failpoint: SIGKILL once test run 3's recording is closed and in place.
  Dir d2;
  const std::string cmd = "STEADYHAND_FAILPOINT=kill:test:3:end " + std::string(sh::test::binary_path()) + " " +
                          experiment(protocol, d2.path / "sessions", "--enrolment 5 --dry-run") + " >/dev/null 2>&1";
  (void)std::system(cmd.c_str());
  const fs::path s2 = d2.path / "sessions" / "paper" / "P03";
  ASSERT_TRUE(fs::exists(s2 / "test-03.shreplay"));
  EXPECT_EQ(manifest(s2)["runs"][5]["status"], "running");
  ASSERT_EQ(run(experiment(protocol, d2.path / "sessions", "--resume --dry-run")).code, 0);
  EXPECT_EQ(manifest(s2)["runs"].size(), 33u);
  EXPECT_EQ(valid_test_runs(manifest(s2)), 30);
}

TEST(ExperimentCommand, ASecondProcessOnTheFolderIsRefusedInOneLineNamingTheHolder) {
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const fs::path session = d.path / "sessions" / "paper" / "P03";
  // A dry run under way, and a second process while it runs: a resume, and a new session.
  const pid_t first = start({"experiment", "--protocol", protocol.string(), "--participant-id", "P03", "--out",
                             (d.path / "sessions").string(), "--enrolment", "5", "--dry-run"});
  ASSERT_GT(first, 0);
  while (!fs::exists(session / "manifest.json")) usleep(1000);
  const std::string holder = "is in use by another process (PID " + std::to_string(first) + ")";
  EXPECT_TRUE(one_line_error(run(experiment(protocol, d.path / "sessions", "--resume --dry-run")), holder));
  EXPECT_TRUE(one_line_error(run(experiment(protocol, d.path / "sessions", "--enrolment 5 --dry-run")), holder));
  int status = 0;
  ASSERT_EQ(waitpid(first, &status, 0), first);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  // The first finished alone: every run, and a report.
  EXPECT_EQ(valid_test_runs(manifest(session)), 30);
  EXPECT_EQ(run("study-report " + session.string() + " --out " + (d.path / "report").string()).code, 0);
}

TEST(ExperimentCommand, AProtocolNamingAFileThatIsNoPathwayWritesNothing) {
  Dir d;
  std::string t = slurp(short_paper_protocol(d.path));
  t.replace(t.find("pathways = [\"1\""), 15, "pathways = [\"/etc/passwd\"");
  spit(d.path / "bad.toml", t);
  EXPECT_TRUE(one_line_error(run(experiment(d.path / "bad.toml", d.path / "sessions", "--enrolment 5 --dry-run")),
                             "key 'test.pathways[0]': '/etc/passwd' is not a pathway file"));
  EXPECT_FALSE(fs::exists(d.path / "sessions"));
}

TEST(StudyReportCommand, OneUnreadableFileIsListedAsLeftOutNeverTheEndOfTheReport) {
  Dir d;
  const fs::path session = complete_session(d, short_paper_protocol(d.path));
  // A 0-byte .partial and a file too short for the header, in the session and in a folder of
  // recordings without a manifest.
  spit(session / "test-31.shreplay.partial", "");
  fs::create_directories(d.path / "more");
  spit(d.path / "more" / "b.shreplay", "SHREPLAY");
  const Output rep = run("study-report " + session.string() + " " + (d.path / "more").string() + " --out " +
                         (d.path / "report").string());
  ASSERT_EQ(rep.code, 0) << rep.text;
  EXPECT_THAT(rep.text, HasSubstr("(30 in the statistics), 2 left out"));
  const std::string md = slurp(d.path / "report" / "report.md");
  EXPECT_THAT(md, HasSubstr("## Files left out"));
  EXPECT_THAT(md, HasSubstr("| " + (d.path / "more" / "b.shreplay").string() + " | offset 0: file too short"));
  EXPECT_THAT(md, HasSubstr("test-31.shreplay.partial | not a run of its session"));
}

TEST(StudyReportCommand, TheManifestGivesTheStatusesOfItsFolder) {
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const fs::path session = complete_session(d, protocol);
  // A copy of a finished run under a name the manifest does not list: not a second valid run.
  fs::copy_file(session / "test-05.shreplay", session / "test-40.shreplay");
  // A run the manifest calls invalid is reported invalid, whatever its file says.
  nlohmann::json m = manifest(session);
  m["runs"][4]["status"] = "invalid";
  m["runs"][4]["reason"] = "the device was lost";
  save_manifest(session, m);
  const Output rep = run("study-report " + session.string() + " --out " + (d.path / "report").string());
  ASSERT_EQ(rep.code, 0) << rep.text;
  EXPECT_THAT(rep.text, HasSubstr("(29 in the statistics), 1 left out"));
  const std::string md = slurp(d.path / "report" / "report.md");
  EXPECT_THAT(md, HasSubstr("test-40.shreplay | not a run of its session"));
  EXPECT_THAT(md, HasSubstr("| invalid | the device was lost |"));
}

// The valid test runs of a report's runs.csv, by cell (pathway/method): their metrics and final
// state hash, the run's place in the order and its file aside.
std::map<std::string, StudyResult> valid_cells(const fs::path& report) {
  std::map<std::string, StudyResult> cells;
  for (ReportRun& r : parse_report_runs_csv(slurp(report / "runs.csv"), "runs.csv"))
    if (counts_in_statistics(r)) {
      r.result.replay.clear();
      const std::string cell = r.pathway + "/" + std::string(method_name(r.method));
      EXPECT_TRUE(cells.emplace(cell, r.result).second) << "two valid runs of " << cell;
    }
  return cells;
}

// What a kill left, for the log: where in the session it landed.
std::string what_a_kill_left(const fs::path& session) {
  if (!fs::exists(session / "manifest.json")) return "no manifest yet";
  const Manifest m = parse_manifest(slurp(session / "manifest.json"), "manifest.json");  // it always reads
  for (const ManifestRun& r : m.runs) {
    if (r.status != RunStatus::Running) continue;
    const fs::path f = session / r.recording;
    if (fs::exists(f)) return "a run running, its recording complete";
    if (!fs::exists(f.string() + ".partial")) return "a run running, no recording yet";
    return fs::file_size(f.string() + ".partial") == 0 ? "a run running, an empty .partial"
                                                       : "a run running, a .partial";
  }
  return next_run(m) ? "between runs" : "the session over";
}

// Hashes every finished run's recording, and fails on one that changed since an earlier kill.
void check_finished_recordings(const fs::path& session, std::map<std::string, std::string>& hashes) {
  if (!fs::exists(session / "manifest.json")) return;
  const Manifest m = parse_manifest(slurp(session / "manifest.json"), "manifest.json");
  for (const ManifestRun& r : m.runs)
    if (r.status == RunStatus::Finished) {
      const std::string h = protocol_hash(slurp(session / r.recording));
      const auto [at, fresh] = hashes.emplace(r.recording, h);
      EXPECT_EQ(at->second, h) << r.recording << " changed after it was finished";
    }
  for (const auto& [name, h] : hashes) {
    EXPECT_TRUE(fs::exists(session / name)) << name << " was finished and is gone";
    if (fs::exists(session / name)) {
      EXPECT_EQ(protocol_hash(slurp(session / name)), h) << name;
    }
  }
}

// The issue's must-show: 50 SIGKILLs at wall-clock delays drawn from a logged seed over a dry run
// of the paper's protocol (short time-outs), each followed by --resume; then the last --resume and
// the report: 30 valid test runs with the metrics of a session that was never killed, and no
// finished recording changed. STEADYHAND_KILL_SEED=N repeats a run of it. CTest: cli.kill_anywhere.
TEST(ExperimentKillAnywhere, FiftyKillsThenResumeGiveTheUnkilledSessionsReport) {
  const char* given = std::getenv("STEADYHAND_KILL_SEED");
  const std::uint64_t seed = given ? std::strtoull(given, nullptr, 10) : std::random_device{}();
  std::printf("kill-anywhere: seed %llu (STEADYHAND_KILL_SEED=%llu repeats it)\n",
              static_cast<unsigned long long>(seed), static_cast<unsigned long long>(seed));
  RecordProperty("kill_seed", std::to_string(seed));
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run(experiment(protocol, d.path / "unkilled", "--enrolment 5 --dry-run")).code, 0);
  const double whole_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(run("study-report " + (d.path / "unkilled").string() + " --out " + (d.path / "r0").string()).code, 0);

  // Delays up to twice the unkilled session's time over 50: the kills fall all through the session.
  std::mt19937_64 rng(seed);
  const fs::path out = d.path / "killed", session = out / "paper" / "P03";
  std::map<std::string, int> landed;
  std::map<std::string, std::string> hashes;  // finished recording → its hash
  for (int k = 0; k < 50; ++k) {
    std::vector<std::string> args = {"experiment", "--protocol", protocol.string(), "--participant-id",
                                     "P03",        "--out",      out.string(),      "--dry-run"};
    if (fs::exists(session / "manifest.json")) {
      args.push_back("--resume");
    } else {
      args.insert(args.end(), {"--enrolment", "5"});
    }
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53;
    const pid_t pid = start(args);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(u * 2.0 * whole_s / 50.0));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    // A command that ended before its kill ended well: never an error.
    if (WIFEXITED(status)) {
      EXPECT_EQ(WEXITSTATUS(status), 0) << "kill " << k;
    }
    ++landed[WIFEXITED(status) ? "after the command ended" : what_a_kill_left(session)];
    check_finished_recordings(session, hashes);
  }
  const Output last = run(experiment(protocol, out, "--resume --dry-run"));
  ASSERT_EQ(last.code, 0) << last.text;
  check_finished_recordings(session, hashes);
  ASSERT_EQ(run("study-report " + session.string() + " --out " + (d.path / "r1").string()).code, 0);
  const std::map<std::string, StudyResult> unkilled = valid_cells(d.path / "r0"), killed = valid_cells(d.path / "r1");
  EXPECT_EQ(killed.size(), 30u);
  for (const auto& [cell, r] : unkilled) {
    ASSERT_TRUE(killed.count(cell)) << cell;
    const StudyResult& k = killed.at(cell);
    EXPECT_TRUE(static_cast<const MetricSummary&>(k) == r && k.completed == r.completed && k.state_hash == r.state_hash)
        << cell;
  }
  const Manifest m = parse_manifest(slurp(session / "manifest.json"), "manifest.json");
  std::printf("kill-anywhere: the unkilled session took %.2f s; 50 kills left:", whole_s);
  for (const auto& [what, n] : landed) std::printf(" %d %s;", n, what.c_str());
  std::printf(" the session then held %zu runs for 33 cells\n", m.runs.size());
}

// Issue 32 item 14: "-rf", "--help" and "-" became session folders of those names.
TEST(ExperimentCommand, AParticipantIdBeginningWithADashIsRefusedBeforeAnythingIsWritten) {
  Dir d;
  const fs::path protocol = short_paper_protocol(d.path);
  const fs::path sessions = d.path / "sessions";
  for (const std::string id : {"-rf", "--help", "-"}) {
    EXPECT_TRUE(
        one_line_error(run("experiment --protocol " + protocol.string() + " --participant-id=" + id + " --out " +
                           sessions.string() + " --enrolment 1 --dry-run"),
                       "--participant-id '" + id + "': expected 1 to 32 of A-Z a-z 0-9 _ -, not beginning with -"))
        << id;
  }
  EXPECT_FALSE(fs::exists(sessions));
}

TEST(StudyReportCommand, RebuildsAStudysReportFromItsRecordingsByteForByte) {
  Dir d;
  const fs::path study = d.path / "study";
  ASSERT_EQ(run("study --participants 2 --pathways 1 --seed 4 --out " + study.string()).code, 0);
  const std::string report = slurp(study / "report.md"), runs = slurp(study / "runs.csv"),
                    summary = slurp(study / "summary.json");
  fs::remove(study / "report.md");
  const Output o = run("study-report " + (study / "runs").string() + " --out " + study.string());
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(slurp(study / "report.md"), report);
  EXPECT_EQ(slurp(study / "runs.csv"), runs);
  EXPECT_EQ(slurp(study / "summary.json"), summary);
  // --verify re-simulates every run and gives the same files.
  const Output v = run("study-report " + (study / "runs").string() + " --verify --out " + (d.path / "v").string());
  ASSERT_EQ(v.code, 0) << v.text;
  EXPECT_THAT(v.text, HasSubstr("every one re-simulated"));
  EXPECT_EQ(slurp(d.path / "v" / "report.md"), report);
}

TEST(StudyReportCommand, BadInputsAreOneLineErrors) {
  Dir d;
  EXPECT_TRUE(one_line_error(run("study-report " + (d.path / "nothing").string() + " --out " + d.path.string()),
                             "no such file or folder"));
  EXPECT_TRUE(
      one_line_error(run("study-report " + d.path.string() + " --out " + (d.path / "r").string()), "no recordings"));
}

}  // namespace

namespace {

bool have_xvfb() { return shell("command -v xvfb-run").code == 0; }

// The window session with the scripted device under Xvfb, stepped (reproducible frames), its
// screens going on by themselves: it reaches run 2 and beyond, writes the participant's screen
// between runs, and its folder is marked dry-run (a scripted device is not a person).
TEST(ExperimentWindowCommand, TheWindowSessionReachesRunTwoWithTheScriptedDevice) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb)";
  Dir d;
  const fs::path protocol = d.path / "window.toml";
  spit(protocol, R"(name = "window"
title = "Window rehearsal"
instructions = "Avoid contact between the ring and the wire."
countdown_s = 0.5
[training]
runs = 1
timeout_s = 0.5
[test]
pathways = ["1", "3"]
methods = ["UC", "DFC6"]
timeout_s = 1.0
)");
  const fs::path shot = d.path / "between.png";
  const Output o = shell("xvfb-run -a -s '-screen 0 1280x720x24 -noreset' " + std::string(sh::test::binary_path()) +
                         " experiment --protocol " + protocol.string() + " --participant-id W01 --enrolment 0 --out " +
                         (d.path / "sessions").string() +
                         " --device scripted --ticks-per-frame 20 --auto-continue 0.3 --no-sound --size 960x540"
                         " --operator-window --operator-screenshot " +
                         (d.path / "operator.png").string() + " --screenshot " + shot.string());
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("session complete"));
  // The operator's window was opened and drawn (960 x 600); the terminal still names no method.
  const std::string op = slurp(d.path / "operator.png");
  ASSERT_GT(op.size(), 24u);
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(op[at]) << 24) | (static_cast<unsigned char>(op[at + 1]) << 16) |
           (static_cast<unsigned char>(op[at + 2]) << 8) | static_cast<unsigned char>(op[at + 3]);
  };
  EXPECT_EQ(be32(16), 960);
  EXPECT_EQ(be32(20), 600);
  EXPECT_FALSE(std::regex_search(o.text, std::regex("\\b(UC|DFC3T|DFC3R|FC6|DFC6|DFC6C)\\b"))) << o.text;
  EXPECT_THAT(o.text, HasSubstr("experiment: run 3/5 · test run 2 of 4 · pathway "));
  const fs::path session = d.path / "sessions" / "window" / "W01";
  const nlohmann::json m = manifest(session);
  EXPECT_TRUE(m["dry_run"].get<bool>());
  EXPECT_EQ(m["device"], "scripted");
  int finished_tests = 0;
  for (const auto& r : m["runs"]) finished_tests += r["block"] == "test" && r["status"] == "finished";
  EXPECT_GE(finished_tests, 2);
  const Output info = run("info " + (session / "test-02.shreplay").string());
  EXPECT_THAT(info.text, HasSubstr("W01"));
  EXPECT_THAT(info.text, HasSubstr("run 2 of 4"));
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 10000u);
  fs::copy_file(shot, fs::temp_directory_path() / "steadyhand-experiment-between-runs.png",
                fs::copy_options::overwrite_existing);
}

}  // namespace
}  // namespace sh::test

namespace sh::test {
namespace {

// A small protocol with the forms: consent, information, a NASA-TLX with its pairs after each
// test run.
fs::path forms_protocol(const fs::path& dir) {
  const fs::path p = dir / "forms.toml";
  spit(p, R"(name = "forms"
countdown_s = 0.0
[test]
pathways = ["1", "2"]
methods = ["UC", "DFC6"]
timeout_s = 1.0
[forms]
consent = "You may stop at any time."
[[forms.information]]
id = "handedness"
prompt = "Which hand do you write with?"
choices = ["left", "right"]
[[forms.questionnaire]]
id = "tlx"
after = "test-run"
nasa_tlx = true
tlx_weights = true
)");
  return p;
}

// kill -9 in the middle of the second questionnaire (its 4th item), then --resume: the first is
// kept byte for byte, the second asked again from its first item, none lost or duplicated.
TEST(ExperimentCommand, AKillDuringAQuestionnaireLosesAndDuplicatesNoAnswer) {
  Dir d;
  const fs::path protocol = forms_protocol(d.path);
  const fs::path session = d.path / "sessions" / "forms" / "P03";
  const std::string cmd = "STEADYHAND_FAILPOINT=kill:form:tlx:2:4 " + std::string(sh::test::binary_path()) + " " +
                          experiment(protocol, d.path / "sessions", "--enrolment 2 --dry-run") + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 128 + 9)) << status;
  const std::string before = slurp(session / "answers.jsonl");
  const std::vector<AnswerRecord> kept = parse_answers(before, "before");
  ASSERT_EQ(kept.size(), 3u);  // consent, information, the first TLX
  EXPECT_EQ(kept[2].after, "test-01");
  EXPECT_EQ(kept[2].answers.size(), 6u + 15u);
  const Output o = run(experiment(protocol, d.path / "sessions", "--resume --dry-run"));
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("experiment: tlx after test-02: 21 answers -> answers.jsonl"));
  const std::string after = slurp(session / "answers.jsonl");
  EXPECT_EQ(after.substr(0, before.size()), before);
  const std::vector<AnswerRecord> all = parse_answers(after, "after");
  ASSERT_EQ(all.size(), 2u + 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(all[2 + static_cast<std::size_t>(i)].after, "test-0" + std::to_string(i + 1));
  // An uninterrupted session of the same participant answers the same.
  const Output clean = run(experiment(protocol, d.path / "clean", "--enrolment 2 --dry-run"));
  ASSERT_EQ(clean.code, 0) << clean.text;
  const std::vector<AnswerRecord> same = parse_answers(slurp(d.path / "clean/forms/P03/answers.jsonl"), "clean");
  ASSERT_EQ(same.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(same[i].answers, all[i].answers);
}

// Two participants' dry runs: answers.csv beside runs.csv, and report.md's per-method medians
// and quartiles of each item with the Friedman test; a malformed answers line stops the report
// with its file and line, a torn last line does not.
TEST(ExperimentCommand, TheReportHasTheAnswersPerMethodAndTheFriedmanTest) {
  Dir d;
  const fs::path protocol = forms_protocol(d.path);
  for (const char* who : {"P01", "P02", "P03"}) {
    const Output o = run("experiment --protocol " + protocol.string() + " --participant-id " + who + " --out " +
                         (d.path / "sessions").string() + " --enrolment " + std::string(who + 2) + " --dry-run");
    ASSERT_EQ(o.code, 0) << o.text;
  }
  // A fourth declined: their folder holds the declined record alone, and the report counts it.
  fs::create_directories(d.path / "sessions" / "forms" / "P04");
  spit(d.path / "sessions" / "forms" / "P04" / "answers.jsonl",
       "{\"form\":\"consent\",\"after\":\"\",\"utc\":\"2026-12-24T15:18:10Z\",\"answers\":{\"consent\":"
       "\"declined\"}}\n");
  const Output rep = run("study-report " + (d.path / "sessions").string() + " --out " + (d.path / "report").string());
  ASSERT_EQ(rep.code, 0) << rep.text;
  const std::string csv = slurp(d.path / "report" / "answers.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "source,participant,protocol,form,after,block,run_index,pathway,method,status,item,value");
  EXPECT_THAT(csv, HasSubstr("dry-run,P02,forms,consent,,,,,,,consent,accepted\n"));
  EXPECT_TRUE(std::regex_search(
      csv, std::regex("dry-run,P01,forms,tlx,test-01,test,1,[12],(UC|DFC6),finished,mental,[0-9]+\n")))
      << csv;
  EXPECT_THAT(csv, HasSubstr(",tlx_weighted,"));
  // 3 participants: 3 lines of consent, 3 of handedness, 4 TLX of 6 + 15 + 2 derived each.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * (2 + 4 * 23) + 1);
  EXPECT_THAT(csv, HasSubstr("experiment,P04,forms,consent,,,,,,,consent,declined\n"));
  const std::string md = slurp(d.path / "report" / "report.md");
  EXPECT_THAT(md, HasSubstr("## Questionnaires"));
  EXPECT_THAT(md, HasSubstr("Consent: 3 accepted, 1 declined; the information step answered by 3"));
  EXPECT_THAT(md, HasSubstr("### tlx: mental\n\n| method | n | median | Q1 | Q3 |"));
  EXPECT_THAT(md, HasSubstr("| UC | 6 | "));
  EXPECT_TRUE(
      std::regex_search(md, std::regex("Friedman test across the methods: chi-square [0-9.]+, df 1, p [0-9.e-]+ "
                                       "\\(3 participants\\)")))
      << md;
  const fs::path answers = d.path / "sessions" / "forms" / "P02" / "answers.jsonl";
  const std::string text = slurp(answers);
  spit(answers, text + "{\"form\":\"t");  // torn: ignored
  EXPECT_EQ(run("study-report " + (d.path / "sessions").string() + " --out " + (d.path / "r2").string()).code, 0);
  spit(answers, text + "{}\n");
  const Output bad = run("study-report " + (d.path / "sessions").string() + " --out " + (d.path / "r3").string());
  EXPECT_EQ(bad.code, 2) << bad.text;
  EXPECT_THAT(bad.text, HasSubstr(answers.string() + ":7: key 'form' is missing"));
  EXPECT_FALSE(fs::exists(d.path / "r3" / "report.md"));
}

// The window with the scripted device and --auto-continue answers the forms as the dry run of
// the same participant does (from the seed), each question a screen of its own ({n} keeps each).
TEST(ExperimentWindowCommand, ARehearsalInTheWindowAnswersTheFormsAsTheDryRunDoes) {
  if (shell("command -v xvfb-run").code != 0) GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb)";
  Dir d;
  const fs::path protocol = d.path / "wforms.toml";
  spit(protocol, R"(name = "wforms"
countdown_s = 0.2
[test]
pathways = ["1"]
methods = ["UC"]
timeout_s = 0.5
[forms]
consent = "You may stop at any time."
[[forms.information]]
id = "handedness"
prompt = "Which hand do you write with?"
choices = ["left", "right", "either"]
[[forms.questionnaire]]
id = "end"
after = "test-block"
[[forms.questionnaire.likert]]
id = "enjoy"
prompt = "I enjoyed it."
points = 7
labels = ["not at all", "very much"]
)");
  const Output o = shell("xvfb-run -a -s '-screen 0 1280x720x24 -noreset' " + std::string(sh::test::binary_path()) +
                         " experiment --protocol " + protocol.string() + " --participant-id W01 --enrolment 4 --out " +
                         (d.path / "window").string() +
                         " --device scripted --ticks-per-frame 20 --auto-continue 0.3 --no-sound --size 960x540"
                         " --screenshot " +
                         (d.path / "screen-{n}.png").string());
  ASSERT_EQ(o.code, 0) << o.text;
  const Output dry = run("experiment --protocol " + protocol.string() + " --participant-id W01 --enrolment 4 --out " +
                         (d.path / "dry").string() + " --dry-run");
  ASSERT_EQ(dry.code, 0) << dry.text;
  const std::vector<sh::AnswerRecord> w = parse_answers(slurp(d.path / "window/wforms/W01/answers.jsonl"), "w");
  const std::vector<sh::AnswerRecord> r = parse_answers(slurp(d.path / "dry/wforms/W01/answers.jsonl"), "d");
  ASSERT_EQ(w.size(), 3u);
  ASSERT_EQ(r.size(), 3u);
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_EQ(w[i].answers, r[i].answers) << i;
  EXPECT_EQ(w[0].answer("consent")->text, "accepted");
  // Consent, information, instructions, next run, the block's questionnaire: five screens.
  for (const char* n : {"001", "002", "005"})
    EXPECT_TRUE(fs::exists(d.path / ("screen-" + std::string(n) + ".png"))) << n;
}

// A bad key of the forms: one line naming the file, line and key, exit code 2, no folder made.
TEST(ExperimentCommand, ABadFormsKeyIsOneLineAndWritesNothing) {
  Dir d;
  const fs::path protocol = forms_protocol(d.path);
  spit(protocol, slurp(protocol) + "[[forms.questionnaire.likert]]\nid = \"x\"\nprompt = \"p\"\nlabels = [\"a\"]\n");
  const Output o = run(experiment(protocol, d.path / "sessions", "--enrolment 0 --dry-run"));
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_TRUE(
      one_line_error(o, protocol.string() + ":21: key 'forms.questionnaire[0].likert[0].labels': 1 labels: 2 to 11"))
      << o.text;
  EXPECT_FALSE(fs::exists(d.path / "sessions"));
}

}  // namespace
}  // namespace sh::test
