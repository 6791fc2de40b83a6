// steadyhand._read_runs(): the runs of experiment sessions and studies as the study report reads
// them (study/report_inputs.hpp), for steadyhand.load_experiment.
#include "bindings.hpp"
#include "int_arg.hpp"

#include "steadyhand/study/report_inputs.hpp"

#include <pybind11/stl.h>

#include <string>
#include <vector>

namespace sh::python {

namespace {

pybind11::dict read_runs(const std::vector<pybind11::object>& paths, bool verify, IntArg<JobsName> jobs) {
  if (paths.empty()) throw pybind11::value_error("path: expected at least one folder or recording");
  if (jobs.value < 0 || jobs.value > kMaxStudyJobs)
    throw pybind11::value_error("jobs: expected 0.." + std::to_string(kMaxStudyJobs) + ", got " +
                                std::to_string(jobs.value));
  std::vector<std::string> inputs;
  const pybind11::module_ os = pybind11::module_::import("os");
  for (const pybind11::object& p : paths) inputs.push_back(os.attr("fspath")(p).cast<std::string>());
  ReportInputOptions o;
  o.verify = verify, o.jobs = static_cast<int>(jobs.value);
  std::vector<std::string> differences;
  o.on_difference = [&](const std::string& d) { differences.push_back(d); };
  ReportInputs in;
  try {
    pybind11::gil_scoped_release release;
    in = read_report_inputs(inputs, o);
  } catch (const InputError& e) {
    // --verify's differences, each naming its recording, before the count.
    std::string what = e.what();
    for (const std::string& d : differences) what += "\n" + d;
    throw InputError(what);
  }
  pybind11::dict runs = runs_dict(in.runs);
  pybind11::array_t<bool> counted(static_cast<pybind11::ssize_t>(in.runs.size()));
  for (std::size_t i = 0; i < in.runs.size(); ++i) counted.mutable_data()[i] = counts_in_statistics(in.runs[i]);
  runs["counted"] = counted;
  pybind11::list answers;
  for (const ReportAnswer& a : in.answers) {
    pybind11::dict d;
    d["source"] = a.source, d["participant"] = a.participant, d["protocol"] = a.protocol, d["form"] = a.form;
    d["after"] = a.after, d["block"] = a.block, d["run"] = a.run_index, d["item"] = a.item;
    if (a.value.numeric)
      d["value"] = std::stod(a.value.text);
    else
      d["value"] = a.value.text;
    answers.append(d);
  }
  pybind11::list excluded;
  for (const ExcludedFile& e : in.excluded) {
    pybind11::dict d;
    d["file"] = e.file, d["reason"] = e.reason;
    excluded.append(d);
  }
  pybind11::dict out;
  out["runs"] = runs;
  out["answers"] = answers;
  out["excluded"] = excluded;
  out["recordings"] = in.recordings;
  return out;
}

}  // namespace

void bind_experiment(pybind11::module_& m) {
  using namespace pybind11::literals;
  m.def("_read_runs", &read_runs, "paths"_a, "verify"_a = false, "jobs"_a = 0,
        "The runs of the recordings under `paths` (experiment sessions, a protocol's folder of them, a study's "
        "folder, recordings) as `steadyhand study-report` reads them (use steadyhand.load_experiment). Returns a "
        "dict: runs (runs.csv's columns as arrays, recording an absolute path, plus counted: bool, the run "
        "enters the statistics), answers (one dict an answer: source, participant, protocol, form, after, "
        "block, run, item, value: float or str), excluded (file, reason of each file that gave no run) and "
        "recordings (the number found). `verify`: re-simulate every run and check its hashes; `jobs`: threads "
        "for re-simulations (0 = all cores). ValueError for a path that is not a folder or a recording, no "
        "recording, a malformed answers file or two valid runs of one cell.");
}

}  // namespace sh::python
