#include "steadyhand/study/experiment.hpp"

#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/base/utc_time.hpp"
#include "steadyhand/devices/participant/model.hpp"
#include "steadyhand/devices/participant/population.hpp"
#include "steadyhand/devices/participant/run.hpp"
#include "steadyhand/engine/assets.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/engine/session_options.hpp"
#include "steadyhand/replays/reader.hpp"
#include "steadyhand/replays/writer.hpp"

#include <signal.h>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

namespace sh {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestName = "manifest.json";

std::string utc_or_empty(const UtcClock& c) { return c ? c() : std::string(); }

// A new session's manifest: the drawn order, every run pending.
Manifest new_manifest(const Protocol& p, const ExperimentOptions& o, const std::string& created) {
  Manifest m;
  m.protocol = p.name;
  m.protocol_path = p.path;
  m.protocol_hash = p.hash;
  m.protocol_files = p.files;
  m.participant_id = o.participant_id;
  m.enrolment = *o.enrolment;
  m.order = std::string(order_mode_name(p.order));
  m.dry_run = o.dry_run;
  m.device = o.device;
  m.created_utc = created;
  m.program_version = STEADYHAND_VERSION;
  m.validity_rule = p.validity;
  for (const ScheduledRun& s : draw_schedule(p, *o.enrolment)) {
    ManifestRun r;
    r.block = s.block;
    r.index = s.index;
    r.pathway = s.pathway;
    r.method = s.method;
    r.timeout_s = s.timeout_s;
    r.seed = run_seed(p.seed, m.enrolment, r.block, r.index);
    m.runs.push_back(r);
  }
  return m;
}

// The refusals of a resume: the folder's session must be this one.
void check_resume(const Manifest& m, const Protocol& p, const ExperimentOptions& o, const std::string& file) {
  if (m.participant_id != o.participant_id)
    throw InputError(file + ": holds participant " + m.participant_id + "'s session, not " + o.participant_id + "'s");
  // Version 1 hashed the protocol's own file alone.
  const std::string now = m.version == 1 && !p.files.empty() ? p.files.front().hash : p.hash;
  if (m.protocol_hash != now) {
    for (const ProtocolFile& was : m.protocol_files)
      for (const ProtocolFile& is : p.files)
        if (was.key == is.key && was.hash != is.hash)
          throw InputError(file + ": " + (is.key == "protocol" ? "the protocol " : is.key + ", the pathway ") +
                           is.path + ", has changed since the session began (hash " + was.hash + ", now " + is.hash +
                           "): refusing to resume");
    throw InputError(file + ": the session was begun with protocol " + m.protocol + " of hash " + m.protocol_hash +
                     "; " + p.path + " has hash " + now + " (a changed protocol): refusing to resume");
  }
  if (o.enrolment && *o.enrolment != m.enrolment)
    throw InputError(file + ": the session has enrolment number " + std::to_string(m.enrolment) + ", not " +
                     std::to_string(*o.enrolment));
  if (m.dry_run != o.dry_run)
    throw InputError(file + (m.dry_run ? ": a dry run's session: resume it with --dry-run"
                                       : ": a session with people: it cannot be resumed as a dry run"));
}

constexpr const char* kLockName = ".session.lock";

// The recording's name as it is on disk: the file, its .partial when the writer never closed it,
// or "" when neither exists (the run never began recording).
std::string name_on_disk(const fs::path& rec) {
  std::error_code ec;
  if (fs::exists(rec, ec)) return rec.filename().string();
  const fs::path partial = rec.string() + ".partial";
  return fs::exists(partial, ec) ? partial.filename().string() : std::string();
}

bool is_manifest_temporary(const std::string& name) { return name.rfind(std::string(kManifestName) + ".tmp-", 0) == 0; }

// Whether the folder holds anything but the session's lock and a manifest's temporary.
bool folder_has_files(const fs::path& d) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(d, ec)) {
    const std::string name = e.path().filename().string();
    if (name != kLockName && !is_manifest_temporary(name)) return true;
  }
  return false;
}

// A manifest's temporary left by a process killed while it saved: with the lock held no one is
// writing it.
void remove_manifest_temporaries(const fs::path& d) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const fs::directory_entry& e : fs::directory_iterator(d, ec))
    if (is_manifest_temporary(e.path().filename().string()) && e.is_regular_file(ec)) stale.push_back(e.path());
  for (const fs::path& p : stale) fs::remove(p, ec);
}

// What a run's recording on disk comes to, for a run the manifest calls running.
struct OnDisk {
  enum Kind { Missing, Empty, Cut, Complete } kind = Missing;
  std::string name;  // the file found ("" when missing)
  std::string problem;
  RunSummary summary;  // Complete
  double dt_s = 0.001;
};

// A complete recording of this very run: the reader reads every chunk and its footer, and the
// header names the participant, block and index.
OnDisk inspect(const fs::path& folder, const Manifest& m, const ManifestRun& r) {
  OnDisk d;
  d.name = r.recording.empty() ? "" : name_on_disk(folder / r.recording);
  if (d.name.empty()) return d;
  const fs::path file = folder / d.name;
  std::error_code ec;
  if (fs::file_size(file, ec) == 0 || ec) {
    d.kind = OnDisk::Empty;
    return d;
  }
  d.kind = OnDisk::Cut;
  try {
    ReplayReader reader(ReplaySource::open(file.string()), d.name);
    const RunInfo& info = reader.header().run;
    if (info.participant_id != m.participant_id || info.protocol != m.protocol || info.block != r.block ||
        info.run_index != r.index) {
      d.problem = d.name + ": the recording of another run";
      return d;
    }
    DecodedChunk chunk;
    while (reader.next(chunk)) {
    }
    if (!reader.complete() || !reader.summary()) {
      d.problem = reader.complete() ? d.name + ": no run summary" : reader.tail_message();
      return d;
    }
    d.kind = OnDisk::Complete;
    d.summary = *reader.summary();
    d.dt_s = reader.header().config.params.dt;
  } catch (const InputError& e) {
    d.problem = e.what();
  }
  return d;
}

}  // namespace

namespace {

// A missed share beside its limit, to two decimals, or more where two would print the limit
// itself ("0.02 % > 0.02 %" for 0.0233 % against 0.02 % reads as a false refusal).
std::string percent_beside(double value, double limit) {
  std::string v = fmt("%.2f", value);
  for (int digits = 3; digits <= 4 && value != limit && std::strtod(v.c_str(), nullptr) == limit; ++digits)
    v = fmt(("%." + std::to_string(digits) + "f").c_str(), value);
  return v;
}

}  // namespace

ValidityCheck check_validity(const RunSummary& s, const ValidityRule& rule) {
  ValidityCheck c;
  if (!s.timing) return c;
  const LoopTimingSummary& t = *s.timing;
  c.judged = true;
  c.device_lost = t.device_lost;
  const double ticks = static_cast<double>(std::max<std::uint64_t>(1, t.ticks));
  const double missed = 100.0 * static_cast<double>(t.missed_deadlines) / ticks;
  const bool miss_ok = missed <= rule.max_missed_percent;
  const bool late_ok = t.lateness_p99_us <= rule.max_lateness_p99_us;
  c.timing_broken = !miss_ok || !late_ok;
  std::vector<std::string> why;
  if (c.device_lost) why.emplace_back("the device was lost");
  if (!miss_ok)
    why.push_back("the haptic loop missed " + std::to_string(t.missed_deadlines) + " of " + std::to_string(t.ticks) +
                  " deadlines (" + percent_beside(missed, rule.max_missed_percent) + " %, more than " +
                  format_double(rule.max_missed_percent) + " %)");
  if (!late_ok)
    why.push_back("the haptic loop's lateness p99 was " + fmt("%.0f", t.lateness_p99_us) + " us (more than " +
                  format_double(rule.max_lateness_p99_us) + " us)");
  for (const std::string& w : why) c.reason += (c.reason.empty() ? "" : "; ") + w;
  c.summary = std::string(c.reason.empty() ? "met: " : "broke: ") + "missed " +
              percent_beside(missed, rule.max_missed_percent) + " % " + (miss_ok ? "<= " : "> ") +
              format_double(rule.max_missed_percent) + " %, lateness p99 " + fmt("%.0f", t.lateness_p99_us) + " us " +
              (late_ok ? "<= " : "> ") + format_double(rule.max_lateness_p99_us) + " us" +
              (c.device_lost ? ", the device was lost" : "");
  return c;
}

std::optional<std::string> invalid_reason(const RunSummary& s, const ValidityRule& rule) {
  const ValidityCheck c = check_validity(s, rule);
  if (c.reason.empty()) return std::nullopt;
  return c.reason;
}

std::uint64_t run_seed(std::uint64_t protocol_seed, int enrolment, const std::string& block, int index) {
  const std::uint64_t b = block == "training" ? 1 : 2;
  return Rng::derive(Rng::derive(protocol_seed, static_cast<std::uint64_t>(enrolment)),
                     b * 100000u + static_cast<std::uint64_t>(index));
}

ExperimentSession::ExperimentSession(Protocol protocol, const ExperimentOptions& options, UtcClock utc)
    : protocol_(std::move(protocol)), options_(options), utc_(std::move(utc)) {
  if (!valid_participant_id(options_.participant_id))
    throw InputError("--participant-id '" + options_.participant_id +
                     "': expected 1 to 32 of A-Z a-z 0-9 _ -, not beginning with -");
  // The protocol whole, every pathway read, before anything is written.
  check_protocol_files(protocol_, assets_dir(options_.assets));
  const fs::path dir = fs::path(options_.out) / protocol_.name / options_.participant_id;
  folder_ = dir.string();
  const fs::path file = dir / kManifestName;
  // A participant who declined is refused whatever the options, before the folder's own checks (a
  // declined session has no manifest). The record is read only, a torn line kept.
  const fs::path answers = dir / kAnswersFileName;
  if (fs::exists(answers))
    for (const AnswerRecord& a :
         parse_answers(read_text_file(answers.string(), kMaxAnswersFileBytes, "the answers file"), answers.string()))
      if (a.form == "consent" && a.answer("consent") == AnswerValue{"declined", false}) {
        // A kill between the record and the session's removal left the session: removed now,
        // under the folder's lock, as the decline would have.
        if (fs::exists(file)) {
          lock_.emplace((dir / kLockName).string(), folder_);
          forget_declined_session();
        }
        throw InputError(answers.string() + ": the participant declined consent: nothing more is recorded for them");
      }
  open_folder(folder_);
  if (fs::exists(file))
    resume_session(file.string());
  else
    begin_session(folder_);
  // Opened for appending once the session is this one (a torn last line cut away here).
  answers_.emplace(answers.string());
}

// Takes the folder's lock, making the folder only for a session that can begin: nothing is
// written for a command that is refused.
void ExperimentSession::open_folder(const std::string& dir) {
  std::error_code ec;
  const bool has_manifest = fs::exists(fs::path(dir) / kManifestName, ec);
  if (!has_manifest) {
    if (options_.resume) throw InputError(folder_ + ": no session to resume (no " + kManifestName + ")");
    if (!options_.enrolment) throw InputError("--enrolment: required to begin a session (the row of the drawn order)");
    if (*options_.enrolment < 0)
      throw InputError("--enrolment " + std::to_string(*options_.enrolment) + ": must be >= 0");
    if (fs::is_directory(dir, ec) && folder_has_files(dir))
      throw InputError(folder_ + ": the folder is not empty but holds no session: refusing to write into it");
    fs::create_directories(dir, ec);
    if (ec) throw InputError(folder_ + ": cannot make the session's folder: " + ec.message());
  }
  lock_.emplace((fs::path(dir) / kLockName).string(), folder_);
}

void ExperimentSession::resume_session(const std::string& file) {
  manifest_ = parse_manifest(read_text_file(file, kMaxSettingsFileBytes, "the manifest"), file);
  if (!options_.resume) {
    // Another participant's session in this folder is refused whatever the options.
    if (manifest_.participant_id != options_.participant_id)
      throw InputError(file + ": holds participant " + manifest_.participant_id + "'s session");
    throw InputError(folder_ + ": already holds " + options_.participant_id +
                     "'s session: add --resume to continue it");
  }
  check_resume(manifest_, protocol_, options_, file);
  // Version 1 drew each run's wire from its index, re-runs too: they keep it.
  if (manifest_.version == 1)
    for (ManifestRun& r : manifest_.runs) r.seed = run_seed(protocol_.seed, manifest_.enrolment, r.block, r.index);
  manifest_.protocol_hash = protocol_.hash;
  manifest_.protocol_files = protocol_.files;
  // Versions 1 and 2 recorded no rule: the protocol's (its hash unchanged) from here on.
  manifest_.validity_rule = protocol_.validity;
  remove_manifest_temporaries(folder_);
  reconcile_with_disk();
  save();
  write_dry_run_marker();
}

void ExperimentSession::begin_session(const std::string& dir) {
  if (options_.resume) throw InputError(folder_ + ": no session to resume (no " + kManifestName + ")");
  if (folder_has_files(dir))
    throw InputError(folder_ + ": the folder is not empty but holds no session: refusing to write into it");
  remove_manifest_temporaries(dir);
  manifest_ = new_manifest(protocol_, options_, utc_or_empty(utc_));
  save();
  write_dry_run_marker();
}

// A declined consent leaves nothing but its record: the session's files go (no run has begun,
// the consent being the first thing asked), the manifest last, so that until it goes the folder
// is still a session its record refuses.
void ExperimentSession::forget_declined_session() {
  const fs::path dir(folder_);
  if (fs::exists(dir / kManifestName)) {
    const Manifest m =
        parse_manifest(read_text_file((dir / kManifestName).string(), kMaxSettingsFileBytes, "the manifest"),
                       (dir / kManifestName).string());
    // Never another participant's data (a folder copied or renamed): only the session of the
    // participant who declined is removed.
    if (m.participant_id != options_.participant_id)
      throw InputError((dir / kManifestName).string() + ": holds participant " + m.participant_id + "'s session, not " +
                       options_.participant_id + "'s, who declined consent: left as it is");
    // Never on a session of ours; a folder made otherwise is left as it is.
    for (const ManifestRun& r : m.runs)
      if (r.status != RunStatus::Pending)
        throw InputError(folder_ + ": a declined consent, yet run " + r.block + "-" + fmt("%02.0f", r.index) +
                         " has begun: left as it is");
  }
  remove_manifest_temporaries(dir);
  std::error_code ec;
  fs::remove(dir / "DRY-RUN", ec);
  if (ec) throw InputError((dir / "DRY-RUN").string() + ": cannot remove: " + ec.message());
  fs::remove(dir / kManifestName, ec);
  if (ec) throw InputError((dir / kManifestName).string() + ": cannot remove: " + ec.message());
}

// A dry run's folder says so to whoever opens it, not only in its manifest (written again on
// resume when a kill came between the manifest and the marker).
void ExperimentSession::write_dry_run_marker() const {
  if (!manifest_.dry_run || fs::exists(fs::path(folder_) / "DRY-RUN")) return;
  AtomicFile marker((fs::path(folder_) / "DRY-RUN").string());
  marker.write("This session was run by the scripted participant (a dry run of the protocol), not by a person.\n");
  marker.commit();
}

void ExperimentSession::save() {
  AtomicFile f((fs::path(folder_) / kManifestName).string());
  f.write(manifest_json(manifest_));
  f.commit();
}

// Each run still marked running: the session stopped during it, or after its recording was
// closed and before its end was saved. The disk says which.
void ExperimentSession::reconcile_with_disk() {
  for (std::size_t i = 0; i < manifest_.runs.size(); ++i)
    if (manifest_.runs[i].status == RunStatus::Running) reconcile_run(i);
}

void ExperimentSession::reconcile_run(std::size_t i) {
  const fs::path folder(folder_);
  const OnDisk d = inspect(folder, manifest_, manifest_.runs[i]);
  ManifestRun& r = manifest_.runs[i];
  r.recording = d.name;
  switch (d.kind) {
    case OnDisk::Complete: {
      // Complete but not renamed: the writer's last step, done here.
      if (d.name.ends_with(".partial")) {
        r.recording = d.name.substr(0, d.name.size() - std::string_view(".partial").size());
        std::error_code ec;
        fs::rename(folder / d.name, folder / r.recording, ec);
        if (ec) throw InputError((folder / d.name).string() + ": cannot rename it into place: " + ec.message());
      }
      const bool ended = d.summary.phase == "completed" || d.summary.phase == "timed-out";
      Ended e = status_of(ended ? RunEnd::Finished : RunEnd::Aborted, d.summary, "");
      if (!ended) e.reason = "stopped while " + d.summary.phase;
      settle(i, e, static_cast<double>(d.summary.ticks) * d.dt_s);
      if (!d.summary.utc_end.empty()) manifest_.runs[i].utc_end = d.summary.utc_end;
      return;
    }
    case OnDisk::Cut:
      r.reason = manifest_reason("cut off: the session stopped during the run (" + d.problem + ")");
      break;
    case OnDisk::Empty:
      r.reason = "cut off before any of the run was recorded: " + d.name + " is empty";
      break;
    case OnDisk::Missing:
      r.reason = "cut off before its recording began: no file on disk";
      break;
  }
  r.status = RunStatus::CutOff;
  schedule_rerun(manifest_, i);
}

// A run's status and reason from how it ended and its summary, by the protocol's validity rule.
ExperimentSession::Ended ExperimentSession::status_of(RunEnd end, const RunSummary& s,
                                                      const std::string& message) const {
  Ended e;
  switch (end) {
    case RunEnd::Finished:
    case RunEnd::TimedOut: {
      const ValidityCheck c = check_validity(s, protocol_.validity);
      e.validity = c.summary;
      if (!c.reason.empty()) {
        e.status = RunStatus::Invalid;
        e.reason = c.reason;
        e.timing_broken = c.timing_broken && !c.device_lost;
      }
      return e;
    }
    case RunEnd::Aborted:
      return {RunStatus::Aborted, "aborted by the operator", "", false};
    case RunEnd::Quit:
      return {RunStatus::Aborted, "the operator quit during the run", "", false};
    case RunEnd::Failed:
      break;
  }
  return {RunStatus::FailedToStart, "could not start: " + message, "", false};
}

// Marks run i ended: its status, its end, and what follows (a re-run, more practice by time). An
// invalid run whose cell has had its most re-runs is not run again: degraded (kept and counted)
// when only the loop's timing broke the rule and the protocol says so, else left invalid.
void ExperimentSession::settle(std::size_t i, Ended e, double duration_s) {
  const ValidityRule& rule = protocol_.validity;
  bool again = e.status != RunStatus::Finished;
  if (e.status == RunStatus::Invalid && reruns_of_cell(manifest_, i) >= rule.max_reruns) {
    again = false;
    const std::string cap = " (its cell has had its " + std::to_string(rule.max_reruns) + " re-runs)";
    if (e.timing_broken && rule.past_max_reruns == PastMaxReruns::Degraded) {
      e.status = RunStatus::Degraded;
      e.reason += "; kept, degraded" + cap;
    } else {
      e.reason += "; not run again" + cap;
    }
  }
  ManifestRun& r = manifest_.runs[i];
  r.utc_end = utc_or_empty(utc_);
  r.duration_s = duration_s;
  r.status = e.status;
  r.reason = manifest_reason(e.reason);
  r.validity = manifest_reason(e.validity);
  const bool training = r.block == "training";
  if (again) schedule_rerun(manifest_, i);
  if (training) extend_training_by_time();
}

SessionConfig ExperimentSession::config_of(std::size_t i) const {
  const ManifestRun& r = manifest_.runs[i];
  SessionOptions so;
  so.pathway = protocol_pathway_file(r.pathway, assets_dir(options_.assets));
  so.method = std::string(method_name(r.method));
  so.assets = options_.assets;
  // Each run its own wire walk, the same for a participant on every machine, on resume, and for a
  // re-run of the run it repeats.
  so.seed = r.seed;
  SessionConfig cfg = so.build();
  cfg.rules.timeout_s = r.timeout_s;
  return cfg;
}

ExperimentScreen ExperimentSession::next_screen(std::size_t i) const {
  const ManifestRun& r = manifest_.runs[i];
  ExperimentScreen s;
  s.kind = ScreenKind::NextRun;
  s.title = r.block == "training" ? "Practice" : "Next run";
  s.lines.push_back(run_label(manifest_, i) + (r.rerun_of ? " (again)" : ""));
  s.lines.push_back("pathway " + r.pathway);
  if (!block_blind(protocol_, r.block)) s.lines.push_back("method " + std::string(method_name(r.method)));
  s.lines.push_back("");
  s.lines.push_back("Avoid contact between the ring and the wire.");
  if (call_operator_) {
    s.lines.push_back("");
    s.lines.push_back(kCallTheExperimenter);
  }
  s.prompt = "Press Space when you are ready.";
  return s;
}

// A break after every N test runs (never after the last), counting the runs ended in this
// process: a resumed session has just had its pause.
bool ExperimentSession::maybe_break(ExperimentFrontEnd& fe, std::size_t i) {
  int total = 0;
  for (const ManifestRun& r : manifest_.runs) total += r.block == "test";
  if (manifest_.runs[i].block != "test" || !break_after(protocol_, test_runs_ended_here_, total)) return true;
  ExperimentScreen s;
  s.kind = ScreenKind::Break;
  s.title = "Break";
  s.lines = {"Take a rest.", "The next run begins when the countdown ends."};
  if (call_operator_) s.lines.insert(s.lines.end(), {"", kCallTheExperimenter});
  return fe.show(s, protocol_.break_s, true) != ScreenEnd::Quit;
}

namespace {

// A run the participant ran to its end: a questionnaire may follow it.
bool ran_to_its_end(const ManifestRun& r) {
  return r.status == RunStatus::Finished || r.status == RunStatus::Degraded || r.status == RunStatus::Invalid;
}

// "test-03": the run's recording without its extension, the answers' `after`.
std::string run_key(const ManifestRun& r) { return r.block + "-" + fmt("%02.0f", r.index); }

bool block_done(const Manifest& m, const std::string& block) {
  bool any = false;
  for (const ManifestRun& r : m.runs) {
    if (r.block != block) continue;
    any = true;
    if (r.status == RunStatus::Pending || r.status == RunStatus::Running) return false;
  }
  return any;
}

}  // namespace

bool ExperimentSession::ask_form(ExperimentFrontEnd& fe, const std::vector<FormQuestion>& qs, const std::string& form,
                                 const std::string& after, std::FILE* log) {
  if (qs.empty() || answers_->has(form, after)) return true;
  AnswerRecord rec;
  rec.form = form;
  rec.after = after;
  // Every item first, then one line: a form cut off is asked again from its first item.
  for (const FormQuestion& q : qs) {
    const int scripted = scripted_answer(protocol_.seed, manifest_.enrolment, q, after);
    const std::optional<int> chosen = fe.ask(q, scripted);
    if (!chosen) return false;
    if (*chosen < 0 || *chosen >= static_cast<int>(q.values.size()))
      throw ProgramError("ExperimentSession::ask_form",
                         "form " + form + ": option " + std::to_string(*chosen) + " of " + q.item + " out of range");
    rec.answers.emplace_back(q.item, AnswerValue{q.values[static_cast<std::size_t>(*chosen)], q.numeric});
  }
  rec.utc = utc_or_empty(utc_);
  answers_->append(rec);
  if (log)
    std::fprintf(log, "experiment: %s%s%s: %zu answers -> %s\n", form.c_str(), after.empty() ? "" : " after ",
                 after.c_str(), rec.answers.size(), kAnswersFileName);
  if (form == "consent" && rec.answer("consent") == AnswerValue{"declined", false}) {
    declined_ = true;
    forget_declined_session();
    if (log) std::fprintf(log, "experiment: the participant declined consent: no run is recorded\n");
    return false;
  }
  return true;
}

bool ExperimentSession::ask_due_forms(ExperimentFrontEnd& fe, std::FILE* log) {
  const ParticipantForms& f = protocol_.forms;
  if (!ask_form(fe, consent_questions(f), "consent", "", log)) return false;
  if (!ask_form(fe, information_questions(f), "information", "", log)) return false;
  const auto after_run = [](const std::string& block) {
    return block == "training" ? FormAfter::TrainingRun : FormAfter::TestRun;
  };
  const auto after_block = [](const std::string& block) {
    return block == "training" ? FormAfter::TrainingBlock : FormAfter::TestBlock;
  };
  for (std::size_t i = 0; i < manifest_.runs.size(); ++i) {
    const ManifestRun& r = manifest_.runs[i];
    if (ran_to_its_end(r))
      for (const Questionnaire& q : f.questionnaires)
        if (q.after == after_run(r.block) && !ask_form(fe, questionnaire_questions(q), q.id, run_key(r), log))
          return false;
    // After the block's last run in the manifest, once every run of it is done.
    const bool last_of_block = i + 1 == manifest_.runs.size() || manifest_.runs[i + 1].block != r.block;
    if (last_of_block && block_done(manifest_, r.block))
      for (const Questionnaire& q : f.questionnaires)
        if (q.after == after_block(r.block) && !ask_form(fe, questionnaire_questions(q), q.id, "block:" + r.block, log))
          return false;
  }
  return true;
}

bool ExperimentSession::run(ExperimentFrontEnd& fe, std::FILE* log) {
  // The consent and the information step first; on resume, any questionnaire a kill cut off.
  if (!ask_due_forms(fe, log)) return false;
  if (!instructions_shown_ && next_run(manifest_)) {
    ExperimentScreen s;
    s.kind = ScreenKind::Instructions;
    // The participant's own title: the protocol's name and title are the operator's.
    s.title = protocol_.participant_title.empty() ? "Instructions" : protocol_.participant_title;
    std::string text = protocol_.instructions;
    for (std::size_t a = 0; a <= text.size();) {
      const std::size_t b = std::min(text.find('\n', a), text.size());
      s.lines.push_back(text.substr(a, b - a));
      a = b + 1;
    }
    while (!s.lines.empty() && s.lines.back().empty()) s.lines.pop_back();
    s.prompt = "Press Space to begin.";
    instructions_shown_ = true;
    if (fe.show(s, 0.0, false) == ScreenEnd::Quit) return false;
  }
  while (const auto i = next_run(manifest_)) {
    if (!maybe_break(fe, *i)) return false;
    if (fe.show(next_screen(*i), 0.0, false) == ScreenEnd::Quit) return false;
    if (!run_one(fe, *i, log)) return false;
    if (!ask_due_forms(fe, log)) return false;
  }
  return true;
}

bool ExperimentSession::run_one(ExperimentFrontEnd& fe, std::size_t i, std::FILE* log) {
  ExperimentRun run;
  try {
    run.config = config_of(i);  // a run whose session cannot be built has not started
  } catch (const InputError& e) {
    fail_run(i, e.what());
    throw;
  }
  call_operator_ = false;
  ManifestRun& r = manifest_.runs[i];
  r.recording = r.block + "-" + fmt("%02.0f", r.index) + ".shreplay";
  const fs::path rec = fs::path(folder_) / r.recording;
  // A finished run is never overwritten.
  if (fs::exists(rec) || fs::exists(rec.string() + ".partial"))
    throw InputError(rec.string() + ": already exists: refusing to overwrite a run's recording");
  r.status = RunStatus::Running;
  r.utc_start = utc_or_empty(utc_);
  save();
  run.recording_path = rec.string();
  run.info.origin = manifest_.dry_run ? "dry-run" : "experiment";
  run.info.participant_id = manifest_.participant_id;
  run.info.protocol = manifest_.protocol;
  run.info.protocol_hash = manifest_.protocol_hash;
  run.info.block = r.block;
  run.info.run_index = r.index;
  int count = 0;
  for (const ManifestRun& x : manifest_.runs) count += x.block == r.block;
  run.info.run_count = count;
  run.info.blind = block_blind(protocol_, r.block);
  run.info.utc_start = r.utc_start;
  run.title = run_label(manifest_, i) + " · pathway " + r.pathway;
  run.blind = run.info.blind;
  run.countdown_s = protocol_.countdown_s;
  RunResult res;
  try {
    res = fe.run(run);
  } catch (const std::exception& e) {
    fail_run(i, e.what());
    throw;
  }
  const std::size_t runs_before = manifest_.runs.size();
  end_run(i, res, run.config.params.dt);
  // The operator's record at once, a line and its warnings; the method only for an operator who
  // asked for it (the terminal may be in the participant's view). The window shows the warnings'
  // existence to the participant as a call for the experimenter, nothing more.
  const RunEndRecord ended = record_of(i, run_summary(res), runs_before);
  if (log) {
    std::fprintf(log, "experiment: %s\n", run_end_line(ended, options_.operator_unblinded).c_str());
    for (const std::string& w : ended.warnings) std::fprintf(log, "WARNING: %s\n", w.c_str());
  }
  fe.run_ended(ended);
  call_operator_ = !ended.warnings.empty();
  return res.end != RunEnd::Quit && res.end != RunEnd::Failed;
}

// Run i's record once it has been settled; `runs_before`: the manifest's runs before it was (a
// re-run appended since is the one it was queued as).
RunEndRecord ExperimentSession::record_of(std::size_t i, const RunSummary& s, std::size_t runs_before) const {
  const ManifestRun& r = manifest_.runs[i];
  RunEndRecord rec;
  rec.position = i + 1;
  rec.total = manifest_.runs.size();
  rec.run = (r.block == "training" ? "" : r.block + " ") + run_label(manifest_, i);
  rec.pathway = r.pathway;
  rec.method = r.method;
  rec.status = r.status;
  rec.reason = r.reason;
  if (s.timing) {
    rec.timed = true;
    rec.missed_percent = 100.0 * static_cast<double>(s.timing->missed_deadlines) /
                         static_cast<double>(std::max<std::uint64_t>(1, s.timing->ticks));
    rec.lateness_p99_us = s.timing->lateness_p99_us;
  }
  // A run the rule judged: which limits it broke, in short (the manifest keeps the sentence).
  if (s.timing && (r.status == RunStatus::Invalid || r.status == RunStatus::Degraded)) {
    const ValidityRule& rule = protocol_.validity;
    std::vector<std::string> broke;
    if (s.timing->device_lost) broke.emplace_back("the device was lost");
    if (rec.missed_percent > rule.max_missed_percent)
      broke.push_back("missed " + percent_beside(rec.missed_percent, rule.max_missed_percent) + " % > " +
                      format_double(rule.max_missed_percent) + " %");
    if (rec.lateness_p99_us > rule.max_lateness_p99_us)
      broke.push_back("p99 " + fmt("%.1f", rec.lateness_p99_us) + " us > " + format_double(rule.max_lateness_p99_us) +
                      " us");
    rec.reason.clear();
    for (const std::string& b : broke) rec.reason += (rec.reason.empty() ? "" : ", ") + b;
  }
  rec.next = next_step(i);
  const std::string which = rec.run + " · pathway " + r.pathway;
  if (s.timing && s.timing->device_lost)
    rec.warnings.push_back("the device was lost during " + which + ": check it before the next run");
  std::string queued;
  // The re-run scheduled just now (at the end of the block): the pending repeat of this cell.
  const int first = r.rerun_of ? r.rerun_of : r.index;
  if (manifest_.runs.size() > runs_before)
    for (std::size_t k = 0; k < manifest_.runs.size(); ++k)
      if (manifest_.runs[k].block == r.block && manifest_.runs[k].rerun_of == first &&
          manifest_.runs[k].status == RunStatus::Pending)
        queued = (r.block == "training" ? "" : r.block + " ") + run_label(manifest_, k);
  const std::string cap = std::to_string(protocol_.validity.max_reruns);
  switch (r.status) {
    case RunStatus::Invalid:
      rec.warnings.push_back(
          which + " is invalid (" + rec.reason + ")" +
          (queued.empty() ? " and not run again: its cell has no valid run" : ": queued again as " + queued));
      break;
    case RunStatus::Degraded:
      rec.warnings.push_back(which + " is degraded (" + rec.reason + "): its cell's " + cap +
                             " re-runs are used up; kept, counted and named in the report");
      break;
    case RunStatus::FailedToStart:
      rec.warnings.push_back(which + " did not start (" + r.reason + ")" +
                             (queued.empty() ? "" : ": queued again as " + queued));
      break;
    default:
      break;
  }
  return rec;
}

// What follows run i as the session stands: the questionnaires due, a break, the next run.
std::string ExperimentSession::next_step(std::size_t i) const {
  const ManifestRun& r = manifest_.runs[i];
  std::vector<std::string> steps;
  const FormAfter run_kind = r.block == "training" ? FormAfter::TrainingRun : FormAfter::TestRun;
  const FormAfter block_kind = r.block == "training" ? FormAfter::TrainingBlock : FormAfter::TestBlock;
  const bool block_over = block_done(manifest_, r.block);
  for (const Questionnaire& q : protocol_.forms.questionnaires)
    if ((q.after == run_kind && ran_to_its_end(r)) || (q.after == block_kind && block_over))
      steps.push_back(q.id + " questionnaire");
  const std::optional<std::size_t> j = next_run(manifest_);
  if (!j) {
    steps.emplace_back("end of session");
  } else {
    int total = 0;
    for (const ManifestRun& x : manifest_.runs) total += x.block == "test";
    if (manifest_.runs[*j].block == "test" && break_after(protocol_, test_runs_ended_here_, total))
      steps.push_back("break " + format_double(protocol_.break_s) + " s");
    const ManifestRun& n = manifest_.runs[*j];
    steps.push_back((n.block == "training" ? "" : n.block + " ") + run_label(manifest_, *j) + " · pathway " +
                    n.pathway + (n.rerun_of ? " (again)" : ""));
  }
  std::string t;
  for (const std::string& x : steps) t += (t.empty() ? "" : ", ") + x;
  return t;
}

std::string run_end_line(const RunEndRecord& r, bool name_method) {
  std::string t =
      "run " + std::to_string(r.position) + "/" + std::to_string(r.total) + " · " + r.run + " · pathway " + r.pathway;
  if (name_method) t += " · " + std::string(method_name(r.method));
  t += std::string(": ") + run_status_name(r.status);
  if (!r.reason.empty()) t += " (" + r.reason + ")";
  if (r.timed)
    t += " · loop missed " + fmt("%.2f", r.missed_percent) + " %, p99 " + fmt("%.0f", r.lateness_p99_us) + " us";
  else
    t += " · loop not timed";
  return t + " · next: " + r.next;
}

// A run that threw: failed to start when nothing of it was recorded, else invalid with the
// error; saved before the error goes on to the user.
void ExperimentSession::fail_run(std::size_t i, const std::string& why) {
  ManifestRun& r = manifest_.runs[i];
  r.recording = r.recording.empty() ? "" : name_on_disk(fs::path(folder_) / r.recording);
  if (r.recording.empty())
    settle(i, {RunStatus::FailedToStart, "could not start: " + why, "", false}, 0.0);
  else
    settle(i, {RunStatus::Invalid, "failed during the run: " + why, "", false}, 0.0);
  save();
}

void ExperimentSession::end_run(std::size_t i, const RunResult& res, double dt_s) {
  const Ended e = status_of(res.end, run_summary(res), res.message);
  ManifestRun& r = manifest_.runs[i];
  r.recording = name_on_disk(fs::path(folder_) / r.recording);
  if (r.block == "test") ++test_runs_ended_here_;
  settle(i, e, static_cast<double>(res.ticks) * dt_s);
  save();
}

// Training by time: another practice run while the practice so far is shorter than asked.
void ExperimentSession::extend_training_by_time() {
  if (protocol_.training.seconds <= 0) return;
  double practised = 0.0;
  int last = 0, practice_runs = 0, test_runs = 0;
  std::size_t at = 0;
  for (std::size_t k = 0; k < manifest_.runs.size(); ++k) {
    const ManifestRun& r = manifest_.runs[k];
    test_runs += r.block == "test" && r.rerun_of == 0;
    if (r.block != "training") continue;
    ++practice_runs;
    if (r.status == RunStatus::Pending || r.status == RunStatus::Running) return;  // one is still to come
    practised += r.duration_s;
    last = std::max(last, r.index);
    at = k + 1;
  }
  if (practised >= protocol_.training.seconds) return;
  // Bounded however short the runs: no more practice than the protocol may draw.
  if (practice_runs + test_runs >= kMaxProtocolRuns || manifest_.runs.size() >= std::size_t{kMaxSessionRuns}) return;
  ManifestRun more;
  more.block = "training";
  more.index = last + 1;
  more.seed = run_seed(protocol_.seed, manifest_.enrolment, more.block, more.index);
  more.pathway = protocol_.training.pathway;
  more.method = protocol_.training.method;
  more.timeout_s = protocol_.training.timeout_s;
  manifest_.runs.insert(manifest_.runs.begin() + static_cast<std::ptrdiff_t>(at), more);
}

DryRunFrontEnd::DryRunFrontEnd(int participant, std::uint64_t seed) : participant_(participant), seed_(seed) {
  // A fault to inject, for the crash tests: STEADYHAND_FAILPOINT=kill:BLOCK:RUN:TICK sends this
  // process SIGKILL during that run at that tick, once a chunk of it is on disk.
  // TICK "end": once the recording is closed and in place, before the session saves the run's end.
  // kill:form:ID:N:ITEM: SIGKILL as item ITEM of the Nth asking of questionnaire ID is answered.
  if (const char* f = std::getenv("STEADYHAND_FAILPOINT"); f && std::strncmp(f, "kill:form:", 10) == 0) {
    char form[40] = {};
    int n = 0, item = 0;
    if (std::sscanf(f, "kill:form:%39[a-z0-9_]:%d:%d", form, &n, &item) != 3 || n < 1 || item < 1)
      throw InputError(std::string("STEADYHAND_FAILPOINT '") + f + "': expected kill:form:ID:N:ITEM");
    form_kill_ = FormKill{form, n, item};
  } else if (f) {
    char block[16] = {}, at[24] = {};
    int run = 0;
    long long tick = 0;
    if (std::sscanf(f, "kill:%15[a-z]:%d:%23s", block, &run, at) != 3 ||
        (std::strcmp(at, "end") != 0 && (std::sscanf(at, "%lld", &tick) != 1 || tick < 1)))
      throw InputError(std::string("STEADYHAND_FAILPOINT '") + f + "': expected kill:BLOCK:RUN:TICK (or :end)");
    kill_ = KillPoint{block, run, static_cast<std::uint64_t>(tick)};
  }
}

ScreenEnd DryRunFrontEnd::show(const ExperimentScreen&, double, bool) { return ScreenEnd::Continue; }

std::optional<int> DryRunFrontEnd::ask(const FormQuestion& q, int scripted) {
  if (form_kill_ && q.form == form_kill_->form) {
    if (q.position == 1) ++form_asked_;
    if (form_asked_ == form_kill_->instance && q.position == form_kill_->item) ::raise(SIGKILL);
  }
  return scripted;
}

RunResult DryRunFrontEnd::run(const ExperimentRun& r) {
  SessionConfig cfg = r.config;
  cfg.input = InputKind::HandTarget;
  Session session(cfg);
  const double dt = session.model().params.dt;
  const ParticipantParams params = ParticipantPopulation{}.sample(seed_, static_cast<std::uint64_t>(participant_));
  ScriptedParticipant participant(params, participant_seed(seed_, static_cast<std::uint64_t>(participant_)), dt);
  RecordingOptions ro;
  ro.path = r.recording_path;
  ro.header.device = "scripted";
  ro.header.device_settings = {{"participant", static_cast<double>(participant_)}};
  ro.header.program_version = STEADYHAND_VERSION;
  ro.header.run = r.info;
  RecordingWriter writer(cfg, ro);
  const bool kill_here = kill_ && kill_->block == r.info.block && kill_->run == r.info.run_index;
  const auto next = [&](const Session& s, TickInput& in) noexcept {
    in.pose = participant.next(s, dt);
    return true;
  };
  const auto after = [&](const TickInput& in, const TickOutput& out) {
    if (!writer.push_waiting(make_tick_record(in, out))) {
      writer.close();  // throws the writer's error (a full disk?) and what it kept
      throw InputError(ro.path + ": recording failed");
    }
    if (kill_here && kill_->tick > 0 && session.ticks() == kill_->tick) {
      while (writer.chunks_written() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ::raise(SIGKILL);
    }
    return true;
  };
  const RunResult run = RunLoop(session).run(next, after);
  RunSummary summary = run_summary(run);
  summary.utc_end = utc_now_iso8601();
  writer.close(summary);
  if (kill_here && kill_->tick == 0) ::raise(SIGKILL);
  return run;
}

}  // namespace sh
