// The runs of any set of recordings as the study report reads them (report_inputs.hpp): moved
// here from `steadyhand study-report` so that Python's load_experiment reads them the same way.
#include "steadyhand/study/report_inputs.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/reader.hpp"
#include "steadyhand/study/answers_file.hpp"
#include "steadyhand/study/experiment.hpp"
#include "steadyhand/study/session_manifest.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

namespace sh {

namespace {

namespace fs = std::filesystem;

bool is_recording(const fs::path& p) {
  const std::string n = p.filename().string();
  const auto ends = [&](const std::string& s) {
    return n.size() >= s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0;
  };
  return ends(".shreplay") || ends(".shreplay.partial");
}

// Every recording under the inputs (folders searched recursively), sorted, and the status the
// session manifests beside them give: in a folder with a manifest, the manifest is the authority.
struct Found {
  std::vector<fs::path> recordings;
  std::map<std::string, const ManifestRun*> manifest_runs;  // by the recording's absolute path
  std::vector<std::string> session_folders;                 // absolute: the folders of the manifests read
  std::vector<Manifest> manifests;
  std::vector<ExcludedFile> excluded;  // an unreadable manifest
  std::vector<ReportAnswer> answers;   // the sessions' answers.jsonl, joined to their runs
};

// A message about `file` without the "FILE: " it begins with, for a list that names the file apart.
// The reason a message gives, without the file it names first: "FILE: why" is "why", and
// "FILE:LINE: why" (a place in the file) is "line LINE: why", as the report's table names the file.
std::string about(const std::string& message, const std::string& file) {
  if (message.rfind(file + ": ", 0) == 0) return message.substr(file.size() + 2);
  const std::size_t n = file.size() + 1;
  if (message.rfind(file + ":", 0) == 0 && n < message.size() && std::isdigit(static_cast<unsigned char>(message[n])))
    return "line " + message.substr(n);
  return message;
}

std::string absolute_of(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p).lexically_normal().string() : a.string();
}

void read_manifests(const std::vector<fs::path>& files, Found& f) {
  f.manifests.reserve(files.size());
  std::vector<fs::path> read;
  for (const fs::path& m : files) {
    try {
      f.manifests.push_back(
          parse_manifest(read_text_file(m.string(), kMaxSettingsFileBytes, "the manifest"), m.string()));
      read.push_back(m);
    } catch (const InputError& e) {
      f.excluded.push_back({m.string(), about(e.what(), m.string()) + " (its recordings report their own status)"});
    }
  }
  for (std::size_t i = 0; i < read.size(); ++i) {
    f.session_folders.push_back(absolute_of(read[i].parent_path()));
    // The participant's answers, read as strictly as written (a torn last line ignored, anything
    // else malformed an error naming its line), and left as they are.
    const fs::path answers = read[i].parent_path() / kAnswersFileName;
    if (fs::exists(answers)) {
      const std::vector<AnswerRecord> recs =
          parse_answers(read_text_file(answers.string(), kMaxAnswersFileBytes, "the answers file"), answers.string());
      const std::vector<ReportAnswer> rows = report_answers_of_session(f.manifests[i], recs);
      f.answers.insert(f.answers.end(), rows.begin(), rows.end());
    }
    for (const ManifestRun& r : f.manifests[i].runs) {
      if (r.recording.empty()) continue;
      f.manifest_runs[absolute_of(read[i].parent_path() / r.recording)] = &r;
      // A run still running (a session killed and not yet resumed) is on disk as its .partial.
      if (r.status == RunStatus::Running)
        f.manifest_runs[absolute_of(read[i].parent_path() / (r.recording + ".partial"))] = &r;
    }
  }
}

Found find_inputs(const std::vector<std::string>& inputs) {
  Found f;
  std::vector<fs::path> manifests, answer_files;
  for (const std::string& in : inputs) {
    const fs::path p(in);
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (fs::is_regular_file(st)) {
      if (!is_recording(p)) throw InputError(in + ": not a recording (.shreplay)");
      f.recordings.push_back(p);
    } else if (fs::is_directory(st)) {
      fs::recursive_directory_iterator it(p, ec), end;
      if (ec) throw InputError(in + ": cannot read the folder: " + ec.message());
      for (; it != end; it.increment(ec)) {
        if (ec) throw InputError(in + ": cannot read the folder: " + ec.message());
        // A recording's name that is not a file to read (a loop of links, one to nowhere) is
        // left out with its reason, as an unreadable recording is.
        std::error_code ee;
        const bool regular = it->is_regular_file(ee);
        if (is_recording(it->path()) && (ee || (!regular && fs::is_symlink(it->symlink_status(ee))))) {
          f.excluded.push_back({it->path().string(), "not a file that can be read: " +
                                                         (ee ? ee.message() : std::string("a link to nothing"))});
          continue;
        }
        if (!regular) continue;
        if (is_recording(it->path())) f.recordings.push_back(it->path());
        if (it->path().filename() == "manifest.json") manifests.push_back(it->path());
        if (it->path().filename() == kAnswersFileName) answer_files.push_back(it->path());
      }
      if (ec) throw InputError(in + ": cannot read the folder: " + ec.message());
    } else if (ec && ec != std::errc::no_such_file_or_directory) {
      throw InputError(in + ": " + ec.message());
    } else {
      throw InputError(in + ": no such file or folder");
    }
  }
  std::sort(f.recordings.begin(), f.recordings.end());
  f.recordings.erase(std::unique(f.recordings.begin(), f.recordings.end()), f.recordings.end());
  std::sort(manifests.begin(), manifests.end());
  read_manifests(manifests, f);
  // A participant who declined consent has a folder with the declined record and no manifest:
  // counted among the consents (the folder names the participant, its parent the protocol).
  std::sort(answer_files.begin(), answer_files.end());
  for (const fs::path& a : answer_files) {
    if (fs::exists(a.parent_path() / "manifest.json")) continue;
    Manifest m;
    m.participant_id = a.parent_path().filename().string();
    m.protocol = a.parent_path().parent_path().filename().string();
    for (const ReportAnswer& r : report_answers_of_session(
             m, parse_answers(read_text_file(a.string(), kMaxAnswersFileBytes, "the answers file"), a.string())))
      if (r.form == "consent") f.answers.push_back(r);
  }
  if (f.recordings.empty() && f.excluded.empty())
    throw InputError("study-report: no recordings (.shreplay) under the inputs given");
  if (f.recordings.empty()) throw InputError(f.excluded.front().file + ": " + f.excluded.front().reason);
  return f;
}

// Why a recording of a session folder gives no run: its manifest does not list it (a stray or a
// leftover file is not one of the session's runs). "" when it is listed or in no session folder.
std::string unlisted(const fs::path& p, const Found& f) {
  const std::string abs = absolute_of(p);
  if (f.manifest_runs.count(abs)) return "";
  const std::string folder = fs::path(abs).parent_path().string();
  for (const std::string& s : f.session_folders)
    if (s == folder) return "not a run of its session: " + folder + "/manifest.json does not list it";
  return "";
}

// A run's status from its own file, when no manifest says: cut off (no footer), aborted (it
// stopped before the far end or its time-out), invalid (the loop's timing), or valid.
void status_from_file(const RecordingMeta& m, ReportRun& r) {
  if (!m.has_footer) {
    r.status = "cut-off";
    r.reason = "no footer: the recording was cut off";
  } else if (!m.summary && m.header.format_version >= 2) {
    // Every writer closes a run with its summary; a file without one lost ticks on the way to the
    // disk (its summary, of more ticks than it holds, is not stored).
    r.status = "incomplete";
    r.reason = "no summary record: the recording does not hold the whole run";
  } else if (!m.summary) {
    r.status = "valid";  // version 1: no summaries
  } else if (m.summary->phase != "completed" && m.summary->phase != "timed-out") {
    r.status = "aborted";
    r.reason = "stopped while " + m.summary->phase;
  } else if (const auto why = invalid_reason(*m.summary)) {
    r.status = "invalid";
    r.reason = *why;
  }
}

// The metrics: the footer's summary, or, without one (version 1, cut off), a re-simulation.
struct Measured {
  RunSummary summary;
  std::uint64_t hash = 0;
  std::string problem;     // --verify: why the re-simulation does not match
  std::string unreadable;  // why it could not be re-simulated at all
};

Measured resimulate(const fs::path& p, const RecordingMeta& meta) {
  const ReplayOutcome o = replay_session(ReplaySource::open(p.string()), p.string());
  Measured m;
  m.summary = run_summary(o.run);
  m.hash = o.run.state_hash;
  if (o.mismatches > 0)
    m.problem = p.string() + ": re-simulation differs at tick " + std::to_string(o.divergence->tick) + ": " +
                o.divergence->what;
  else if (meta.has_footer && meta.footer.final_hash != o.run.state_hash)
    m.problem = p.string() + ": the final state hash differs from the footer's";
  else if (!o.summary_difference.empty())
    m.problem = p.string() + ": the summary record differs from the re-simulation: " + o.summary_difference;
  return m;
}

ReportRun report_run(const fs::path& p, const RecordingMeta& meta, const Measured& m, const Found& found,
                     const std::string& relative_to) {
  const ReplayHeader& h = meta.header;
  ReportRun r;
  r.source =
      h.run.origin == "study" || h.run.origin == "experiment" || h.run.origin == "dry-run" ? h.run.origin : "recording";
  r.participant = h.run.participant_id.empty() ? p.stem().string() : h.run.participant_id;
  r.protocol = h.run.protocol;
  r.block = h.run.block.empty() ? "test" : h.run.block;
  r.run_index = h.run.run_index;
  r.pathway = h.config.pathway.name;
  r.method = h.config.method;
  r.blind = h.run.blind;
  r.deformation_speed_mm_s = h.config.pathway.walk.speed_mm_s;
  r.theta = h.config.params.theta;
  for (const auto& [k, v] : h.device_settings)
    if (k == "study_seed") r.study_seed = v;
  status_from_file(meta, r);
  if (const auto it = found.manifest_runs.find(absolute_of(p)); it != found.manifest_runs.end()) {
    const ManifestRun& mr = *it->second;
    r.status = mr.status == RunStatus::Finished ? "valid" : run_status_name(mr.status);
    r.reason = mr.reason;
  }
  // A tail that does not check out (the footer or the summary record does not match the chunks,
  // a second summary, a summary out of range) is the file's damage whatever a manifest says: its
  // summary is not believed, and its metrics are the valid chunks' re-simulated.
  if (!meta.tail_problem.empty()) {
    r.status = "damaged";
    r.reason = "damaged tail at offset " + std::to_string(meta.tail_problem_offset) + ": " + meta.tail_problem;
  }
  r.result.completed = m.summary.phase == "completed";
  static_cast<MetricSummary&>(r.result) = m.summary;
  r.result.state_hash = m.hash;
  r.result.replay =
      relative_to.empty() ? absolute_of(p) : fs::relative(fs::absolute(p), fs::absolute(relative_to)).string();
  return r;
}

// The metrics of each readable run: from its footer, unless it has none or --verify asks to
// re-simulate; a run that cannot be re-simulated is left out with its reason.
std::vector<Measured> measure(const std::vector<fs::path>& files, const std::vector<RecordingMeta>& metas,
                              const std::vector<std::string>& left_out, bool verify, int jobs) {
  const std::size_t n = files.size();
  std::vector<Measured> measured(n);
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::exception_ptr failure;  // the program's own error, not the file's
  const auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      if (!left_out[i].empty()) continue;
      try {
        if (verify || !metas[i].summary) {
          measured[i] = resimulate(files[i], metas[i]);
        } else {
          measured[i].summary = *metas[i].summary;
          measured[i].hash = metas[i].footer.final_hash;
        }
      } catch (const InputError& e) {
        measured[i].unreadable = e.what();
      } catch (...) {
        std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const unsigned threads = std::max(1u, jobs > 0 ? static_cast<unsigned>(jobs) : std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return measured;
}

}  // namespace

ReportInputs read_report_inputs(const std::vector<std::string>& inputs, const ReportInputOptions& o) {
  Found found = find_inputs(inputs);
  const std::size_t n = found.recordings.size();
  std::vector<RecordingMeta> metas(n);
  std::vector<std::string> left_out(n);  // why a file gives no run ("" when it gives one)
  for (std::size_t i = 0; i < n; ++i) {
    left_out[i] = unlisted(found.recordings[i], found);
    if (!left_out[i].empty()) continue;
    try {
      metas[i] = read_recording_meta(found.recordings[i].string());
    } catch (const InputError& e) {
      left_out[i] = e.what();
    }
  }
  const std::vector<Measured> measured = measure(found.recordings, metas, left_out, o.verify, o.jobs);
  std::size_t bad = 0;
  for (const Measured& x : measured)
    if (!x.problem.empty()) {
      if (o.on_difference) o.on_difference(x.problem);
      ++bad;
    }
  if (bad > 0)
    throw InputError("study-report: " + std::to_string(bad) + " of " + std::to_string(n) +
                     " recordings do not re-simulate to their hashes and summaries");
  ReportInputs in;
  in.recordings = n;
  std::vector<ReportRun> runs;
  in.excluded = std::move(found.excluded);
  for (std::size_t i = 0; i < n; ++i) {
    if (left_out[i].empty() && !measured[i].unreadable.empty()) left_out[i] = measured[i].unreadable;
    if (left_out[i].empty()) {
      runs.push_back(report_run(found.recordings[i], metas[i], measured[i], found, o.relative_to));
      in.configs.emplace(runs.back().result.replay, metas[i].header.config);
      continue;
    }
    // The manifest's word on it, when it has one.
    if (const auto it = found.manifest_runs.find(absolute_of(found.recordings[i])); it != found.manifest_runs.end())
      left_out[i] += " (the manifest: " + std::string(run_status_name(it->second->status)) +
                     (it->second->reason.empty() ? "" : ", " + it->second->reason) + ")";
    in.excluded.push_back({found.recordings[i].string(), about(left_out[i], found.recordings[i].string())});
  }
  in.runs = canonical_runs(std::move(runs));
  in.answers = std::move(found.answers);
  return in;
}

}  // namespace sh
