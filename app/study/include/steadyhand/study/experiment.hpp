#pragma once
/// The experiment with people (the paper's section III-B): one participant's session of a
/// protocol — the instructions, the training runs, the test runs in the drawn order, breaks — in
/// a folder of its own that survives a crash.
///
/// The session moves through its runs by itself (like the dVRK's data collection) and saves after
/// every run (like PsychoPy's ExperimentHandler): the manifest is written atomically when a run
/// starts and when it ends, every run is recorded, and `resume` continues at the first unfinished
/// run of the same drawn order. A run that was aborted, invalid (the device was lost, or the
/// haptic loop missed more than 0.1 % of its deadlines), cut off or failed to start is kept,
/// marked, and re-run at the end of its block with its own wire (its seed). A finished run is
/// never overwritten.
///
/// The folder has one writer: the session holds an exclusive lock (`.session.lock`, flock) for its
/// life, and a second process is refused. The manifest is the authority on every run's status;
/// resume reconciles it with the disk first (ExperimentSession's constructor).
///
/// Where the runs happen is the front end's business: the game window (app/game's
/// ExperimentWindow, through the command line) or, for a dry run, no window and the scripted
/// participant (DryRunFrontEnd).
#include "steadyhand/base/file_lock.hpp"
#include "steadyhand/engine/session.hpp"
#include "steadyhand/replays/header.hpp"
#include "steadyhand/replays/summary.hpp"
#include "steadyhand/study/answers_file.hpp"
#include "steadyhand/study/forms.hpp"
#include "steadyhand/study/protocol.hpp"
#include "steadyhand/study/session_manifest.hpp"

#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sh {

/// Which screen it is: the front end may add to it (the instructions, how its device moves the ring).
enum class ScreenKind : std::uint8_t { Instructions, NextRun, Break };

/// A screen between runs: the instructions, the next run, a break. What the participant reads:
/// no method in a blind block, never the protocol's name or title.
struct ExperimentScreen {
  ScreenKind kind = ScreenKind::NextRun;
  std::string title;
  std::vector<std::string> lines;
  /// The one line that says how to go on ("Press Space to begin."), shown once by the front end;
  /// a screen with a countdown has none.
  std::string prompt;
};

/// One run for the front end to carry out.
struct ExperimentRun {
  SessionConfig config;        ///< the run's session (its time-out in config.rules.timeout_s)
  std::string recording_path;  ///< the exact file to record to (its folder exists)
  RunInfo info;                ///< for the recording's header
  std::string title;           ///< "run 7 of 30 · pathway 3", shown during the run
  bool blind = true;           ///< the block is blind (block_blind): nothing on screen depends on the method
  double countdown_s = 3.0;    ///< before the run starts, s
};

/// What the operator is told when a run ends: one record, a line on the terminal and the same in
/// the operator's window. It names the method (`method`) but run_end_line writes it only when asked.
struct RunEndRecord {
  std::size_t position = 0;  ///< the run's place in the manifest, 1-based
  std::size_t total = 0;     ///< the manifest's runs now (re-runs included)
  std::string run;           ///< "test run 4 of 30", "practice run 2 of 3"
  std::string pathway;
  Method method = Method::UC;
  RunStatus status = RunStatus::Finished;
  std::string reason;  ///< why it does not count as it stands ("" for a valid run)
  bool timed = false;  ///< a haptic loop ran it (a dry run or stepped mode: no timing)
  double missed_percent = 0.0;
  double lateness_p99_us = 0.0;
  /// What comes next: "tlx questionnaire, break 60 s, test run 5 of 30 · pathway 2", "end of session".
  std::string next;
  /// What the operator must act on, each one line (without "WARNING: "): a run invalid and queued
  /// again, the device lost, a cell's re-runs used up.
  std::vector<std::string> warnings;
};

/// The record in one line: "run 7/33 · test run 4 of 30 · pathway 3: invalid: <why> · loop missed
/// 0.35 %, p99 41 us · next: test run 5 of 30 · pathway 2"; the method (" · DFC3T" after the
/// pathway) only with `name_method`.
std::string run_end_line(const RunEndRecord& r, bool name_method);

/// The line a between-run screen shows the participant after a run the operator must look at: it
/// says only that (no method, no cause).
inline constexpr const char* kCallTheExperimenter = "Please call the experimenter before you go on.";

/// Where the runs happen.
class ExperimentFrontEnd {
 public:
  virtual ~ExperimentFrontEnd() = default;
  /// Shows a screen. countdown_s > 0: for that long (skippable: the operator may end it early);
  /// 0: until the participant goes on.
  virtual ScreenEnd show(const ExperimentScreen& screen, double countdown_s, bool skippable) = 0;
  /// Carries out one run, recording it, and closes the recording with its summary. The result's
  /// `end`: Quit, the session stops and the run is re-run on resume; Failed, `message` says why.
  virtual RunResult run(const ExperimentRun& run) = 0;
  /// Asks one question of a form: the index of the option chosen, or nullopt when the operator
  /// quit (the form is asked again, from its first item, on resume). `scripted`: the answer a
  /// rehearsal gives (scripted_answer); a front end with no one to ask (the dry run, a test's)
  /// returns it, which is what this default does.
  virtual std::optional<int> ask(const FormQuestion& question, int scripted) {
    (void)question;
    return scripted;
  }
  /// A run has ended: its record, for an operator's window (the default shows it nowhere; the
  /// session writes it to its log).
  virtual void run_ended(const RunEndRecord& record) { (void)record; }
};

/// The answers file's name in a session's folder.
inline constexpr const char* kAnswersFileName = "answers.jsonl";

/// How a finished run's haptic loop stands against a validity rule.
struct ValidityCheck {
  bool judged = false;         ///< a haptic loop ran it (a dry run or stepped mode has no timing to judge)
  bool device_lost = false;    ///< the device was lost during the run
  bool timing_broken = false;  ///< too many missed deadlines or too late a 99th percentile
  /// "met: missed 0.02 % <= 0.5 %, lateness p99 41 us <= 500 us", "broke: …", "" when not judged.
  std::string summary;
  /// Why it does not count ("the haptic loop missed 35 of 10000 deadlines (0.35 %, more than
  /// 0.1 %)", "the device was lost"), "" when it does.
  std::string reason;
};

/// The run's loop timing held against `rule` (the device lost breaks every rule).
ValidityCheck check_validity(const RunSummary& s, const ValidityRule& rule);

/// Why a finished run does not count under `rule` (by default the protocol format's default), or
/// nullopt: check_validity's reason.
std::optional<std::string> invalid_reason(const RunSummary& s, const ValidityRule& rule = {});

/// The session seed of a run's wire: the protocol's seed, the enrolment number, the block and the
/// run's index in it (a re-run keeps the seed of the run it repeats: ManifestRun::seed).
std::uint64_t run_seed(std::uint64_t protocol_seed, int enrolment, const std::string& block, int index);

/// The UTC time now, "2026-12-16T17:02:13Z".
using UtcClock = std::function<std::string()>;

struct ExperimentOptions {
  std::string participant_id;    ///< [A-Za-z0-9_-]{1,32}
  std::string out = "sessions";  ///< the folder of sessions: <out>/<protocol>/<participant>/
  std::optional<int> enrolment;  ///< required for a new session; a resumed one keeps its own
  bool resume = false;
  bool dry_run = false;  ///< the scripted participant and no window (the folder is marked)
  std::string device;    ///< recorded in the manifest
  std::string assets;    ///< assets folder ("" = the default)
  /// The progress lines name each run's method. Off by default: a terminal may be in the
  /// participant's view, so by default it says "test run 7 of 30: finished" and no more.
  bool operator_unblinded = false;
};

class ExperimentSession {
 public:
  /// Opens the participant's folder: a new session (enrolment given, the folder new or empty) or,
  /// with resume, the one there. Refuses, with one line (InputError): a bad participant ID; a
  /// folder that holds a session without resume; resume without a session, or with a protocol
  /// whose hash differs (naming the file that changed), another participant's session, or another
  /// enrolment number; a dry run resuming a session with people or the reverse; a protocol that
  /// does not check out whole (check_protocol_files, before anything is written); a folder another
  /// process holds ("… in use by another process (PID N)"). On resume each run the manifest calls
  /// running is reconciled with its recording on disk: complete and verified, it is what it
  /// recorded (finished, or invalid or aborted as its summary says) and not run again; cut, empty or
  /// missing, it is cut off with that reason and scheduled again.
  ExperimentSession(Protocol protocol, const ExperimentOptions& options, UtcClock utc);

  const Manifest& manifest() const noexcept { return manifest_; }
  const Protocol& protocol() const noexcept { return protocol_; }
  /// <out>/<protocol>/<participant>
  const std::string& folder() const noexcept { return folder_; }
  /// The participant's answers so far (answers.jsonl).
  const AnswersFile& answers() const { return *answers_; }
  /// The participant declined the consent: the session ended with no run.
  bool declined() const noexcept { return declined_; }

  /// Runs the remaining runs through the front end. True when every run is done, false when the
  /// operator quit (the session can be resumed). Progress lines go to `log` (may be null).
  bool run(ExperimentFrontEnd& front_end, std::FILE* log);

  /// The session configuration of run i of the manifest.
  SessionConfig config_of(std::size_t i) const;

 private:
  void save();
  void open_folder(const std::string& dir);
  void begin_session(const std::string& dir);
  void resume_session(const std::string& file);
  void reconcile_with_disk();
  void reconcile_run(std::size_t i);
  void write_dry_run_marker() const;
  void forget_declined_session();
  void fail_run(std::size_t i, const std::string& why);
  /// How a run ended, by the protocol's validity rule.
  struct Ended {
    RunStatus status = RunStatus::Finished;
    std::string reason;
    std::string validity;        // ValidityCheck::summary
    bool timing_broken = false;  // the rule broken by the loop's timing alone (a degraded run, past the cap)
  };
  Ended status_of(RunEnd end, const RunSummary& s, const std::string& message) const;
  void settle(std::size_t i, Ended e, double duration_s);
  bool run_one(ExperimentFrontEnd& fe, std::size_t i, std::FILE* log);
  RunEndRecord record_of(std::size_t i, const RunSummary& s, std::size_t runs_before) const;
  std::string next_step(std::size_t i) const;
  void end_run(std::size_t i, const RunResult& r, double dt_s);
  bool maybe_break(ExperimentFrontEnd& fe, std::size_t i);
  void extend_training_by_time();
  ExperimentScreen next_screen(std::size_t i) const;
  /// The forms due and not answered, in order (consent, information, then after each run or
  /// block that has ended); each asked and its line appended. False: the operator quit, or the
  /// consent was declined (declined_).
  bool ask_due_forms(ExperimentFrontEnd& fe, std::FILE* log);
  bool ask_form(ExperimentFrontEnd& fe, const std::vector<FormQuestion>& qs, const std::string& form,
                const std::string& after, std::FILE* log);

  Protocol protocol_;
  ExperimentOptions options_;
  UtcClock utc_;
  std::string folder_;
  Manifest manifest_;
  std::optional<FileLock> lock_;  // held for the session's life: one writer
  int test_runs_ended_here_ = 0;  // test runs ended in this process (breaks count these)
  bool instructions_shown_ = false;
  std::optional<AnswersFile> answers_;
  bool declined_ = false;
  bool call_operator_ = false;  // the last run ended with a warning: the next screen says so
};

/// The dry run's front end: each run headless with the scripted participant (participant index
/// `participant` of the default population, seeded by `seed`), as fast as it goes, recorded; the
/// screens pass at once.
class DryRunFrontEnd : public ExperimentFrontEnd {
 public:
  DryRunFrontEnd(int participant, std::uint64_t seed);
  ScreenEnd show(const ExperimentScreen& screen, double countdown_s, bool skippable) override;
  RunResult run(const ExperimentRun& run) override;
  /// The scripted answer (STEADYHAND_FAILPOINT=kill:form:ID:N:ITEM: SIGKILL as item ITEM of the
  /// Nth asking of questionnaire ID in this process is about to be answered).
  std::optional<int> ask(const FormQuestion& question, int scripted) override;

 private:
  struct FormKill {
    std::string form;
    int instance = 1;
    int item = 1;
  };
  std::optional<FormKill> form_kill_;
  int form_asked_ = 0;  // instances of form_kill_->form begun
  struct KillPoint {
    std::string block;
    int run = 0;
    std::uint64_t tick = 0;  ///< 0: once the recording is closed, before the run's end is saved
  };
  int participant_;
  std::uint64_t seed_;
  std::optional<KillPoint> kill_;
};

}  // namespace sh
