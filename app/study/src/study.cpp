#include "steadyhand/study/study.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/study/stats.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

namespace sh {

std::vector<StudyJob> study_jobs(const StudyOptions& o) {
  std::vector<StudyJob> jobs;
  const int per = o.pathways * static_cast<int>(o.methods.size());
  for (int p = 0; p < o.participants; ++p) {
    // The participant's randomised order over its (pathway, method) runs: a Fisher–Yates shuffle
    // with the project's generator, so the order is the same on every machine.
    std::vector<int> order(static_cast<std::size_t>(per));
    for (int i = 0; i < per; ++i) order[static_cast<std::size_t>(i)] = i;
    Rng rng(Rng::derive(o.seed, 0x0de5'0000ULL + static_cast<std::uint64_t>(p)));
    for (int i = per - 1; i > 0; --i) {
      const int j = static_cast<int>(rng.next_u64() % static_cast<std::uint64_t>(i + 1));
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
    }
    std::vector<int> position(static_cast<std::size_t>(per));
    for (int i = 0; i < per; ++i) position[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;
    for (int w = 0; w < o.pathways; ++w)
      for (std::size_t m = 0; m < o.methods.size(); ++m) {
        StudyJob j;
        j.participant = p;
        j.pathway = w + 1;
        j.method = o.methods[m];
        j.order = position[static_cast<std::size_t>(w * static_cast<int>(o.methods.size()) + static_cast<int>(m))];
        j.index = jobs.size();
        jobs.push_back(j);
      }
  }
  return jobs;
}

std::vector<StudyJob> shard_jobs(const StudyOptions& o) {
  std::vector<StudyJob> all = study_jobs(o), mine;
  for (const StudyJob& j : all)
    if (static_cast<int>(j.index % static_cast<std::size_t>(o.shard_count)) == o.shard_index) mine.push_back(j);
  return mine;
}

std::vector<StudyRow> run_study(const StudyOptions& o, const std::function<StudyResult(const StudyJob&)>& run,
                                const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::vector<StudyJob> jobs = shard_jobs(o);
  std::vector<StudyRow> rows(jobs.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned n_threads =
      std::max(1u, std::min<unsigned>(o.jobs > 0 ? static_cast<unsigned>(o.jobs) : hw,
                                      static_cast<unsigned>(std::max<std::size_t>(1, jobs.size()))));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex m;
  std::condition_variable cv;
  std::exception_ptr failure;
  // Each worker takes the next job index; results land in their own slot, so the output does not
  // depend on the number of threads or on which finished first.
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      try {
        rows[i] = {jobs[i], run(jobs[i])};
      } catch (...) {
        std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
        next.store(jobs.size());
      }
      done.fetch_add(1);
      cv.notify_one();
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < n_threads; ++t) threads.emplace_back(worker);
  {
    std::unique_lock lock(m);
    while (done.load() < jobs.size() && !failure) {
      cv.wait_for(lock, std::chrono::milliseconds(200));
      if (progress) progress(done.load(), jobs.size());
    }
  }
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  if (progress) progress(jobs.size(), jobs.size());
  return rows;
}

namespace {

constexpr const char* kRunsHeader =
    "participant,pathway,method,order,completed,mean_separation_mm,contact_percent,mean_power_mW,"
    "energy_absorbed_mJ,completion_s,replay";

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> f;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    f.emplace_back(line.substr(start, c == std::string_view::npos ? line.npos : c - start));
    if (c == std::string_view::npos) return f;
    start = c + 1;
  }
}

// Per-method samples of one metric, in the order of o.methods.
std::vector<std::vector<double>> by_method(const std::vector<StudyRow>& rows, const std::vector<Method>& methods,
                                           double StudyResult::*metric) {
  std::vector<std::vector<double>> g(methods.size());
  for (const StudyRow& r : rows)
    for (std::size_t m = 0; m < methods.size(); ++m)
      if (methods[m] == r.job.method) g[m].push_back(r.result.*metric);
  return g;
}

// The paper's Table II and the significance marks of Tables III and IV, for comparison.
struct PaperRow {
  Method m;
  double sep_mean, sep_sd, contact_mean, contact_sd;
};
constexpr std::array<PaperRow, 5> kPaperTable2 = {{{Method::UC, 0.14, 0.09, 82.2, 9.5},
                                                   {Method::DFC3T, 1.20, 0.50, 23.4, 22.4},
                                                   {Method::DFC3R, 0.17, 0.11, 82.1, 10.8},
                                                   {Method::FC6, 1.06, 0.56, 34.0, 23.9},
                                                   {Method::DFC6, 1.57, 0.50, 12.8, 13.3}}};
// Pairs in the order (UC,DFC3T) (UC,DFC3R) (UC,FC6) (UC,DFC6) (DFC3T,DFC3R) (DFC3T,FC6) (DFC3T,DFC6)
// (DFC3R,FC6) (DFC3R,DFC6) (FC6,DFC6).
constexpr std::array<const char*, 10> kPaperTable3 = {"**", "", "**", "**", "**", "", "**", "**", "**", "**"};
constexpr std::array<const char*, 10> kPaperTable4 = {"**", "", "**", "**", "**", "*", "*", "**", "**", "**"};

const char* mark(double p) { return p < 0.05 ? "**" : (p < 0.10 ? "*" : ""); }

bool paper_methods(const std::vector<Method>& m) {
  return m.size() == 5 && std::equal(m.begin(), m.end(), kAllMethods.begin());
}

void tukey_table(std::ostringstream& s, const std::vector<Method>& methods, const std::vector<stats::TukeyPair>& t,
                 const std::array<const char*, 10>* paper) {
  s << "| |";
  for (std::size_t c = 1; c < methods.size(); ++c) s << " " << method_name(methods[c]) << " |";
  s << "\n|---|";
  for (std::size_t c = 1; c < methods.size(); ++c) s << "---|";
  s << "\n";
  for (std::size_t r = 0; r + 1 < methods.size(); ++r) {
    s << "| " << method_name(methods[r]) << " |";
    for (std::size_t c = 1; c < methods.size(); ++c) {
      if (c <= r) {
        s << " |";
        continue;
      }
      std::size_t idx = 0;
      for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i].a == static_cast<int>(r) && t[i].b == static_cast<int>(c)) idx = i;
      s << " " << mark(t[idx].p);
      if (paper) s << " (" << ((*paper)[idx][0] ? (*paper)[idx] : "–") << ")";
      s << " |";
    }
    s << "\n";
  }
}

}  // namespace

std::string runs_csv(const std::vector<StudyRow>& rows) {
  std::string s = std::string(kRunsHeader) + "\n";
  for (const StudyRow& r : rows) {
    s += std::to_string(r.job.participant + 1) + "," + std::to_string(r.job.pathway) + "," +
         std::string(method_name(r.job.method)) + "," + std::to_string(r.job.order + 1) + "," +
         (r.result.completed ? "1" : "0");
    for (double v : {r.result.mean_separation_mm, r.result.contact_percent, r.result.mean_power_mW,
                     r.result.energy_absorbed_mJ, r.result.completion_s}) {
      s += ',';
      append_double(s, v);
    }
    s += "," + r.result.replay + "\n";
  }
  return s;
}

std::vector<StudyRow> parse_runs_csv(const std::string& text, const std::string& name) {
  std::vector<StudyRow> rows;
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1) {
      if (line != kRunsHeader) throw InputError(name + ":1: not a runs.csv header (expected '" + kRunsHeader + "')");
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line);
    const std::string at = name + ":" + std::to_string(n) + ": ";
    if (f.size() != 11) throw InputError(at + std::to_string(f.size()) + " columns, expected 11");
    StudyRow r;
    const auto num = [&](std::size_t c) {
      const auto d = parse_double(f[c]);
      if (!d) throw InputError(at + "column " + std::to_string(c + 1) + ": '" + f[c] + "' is not a number");
      return *d;
    };
    r.job.participant = static_cast<int>(num(0)) - 1;
    r.job.pathway = static_cast<int>(num(1));
    const auto m = parse_method(f[2]);
    if (!m) throw InputError(at + "column 3: unknown method '" + f[2] + "'");
    r.job.method = *m;
    r.job.order = static_cast<int>(num(3)) - 1;
    r.result.completed = num(4) != 0.0;
    r.result.mean_separation_mm = num(5);
    r.result.contact_percent = num(6);
    r.result.mean_power_mW = num(7);
    r.result.energy_absorbed_mJ = num(8);
    r.result.completion_s = num(9);
    r.result.replay = f[10];
    rows.push_back(r);
  }
  if (n == 0) throw InputError(name + ": empty file");
  return rows;
}

std::string summary_json(const StudyOptions& o, const std::vector<StudyRow>& rows) {
  nlohmann::ordered_json j;
  j["participants"] = o.participants;
  j["pathways"] = o.pathways;
  j["seed"] = o.seed;
  j["deformation_speed_mm_s"] = o.deformation_speed_mm_s;
  j["theta"] = o.theta ? nlohmann::ordered_json(*o.theta) : nlohmann::ordered_json(0.4);
  j["runs"] = rows.size();
  std::size_t completed = 0;
  for (const StudyRow& r : rows) completed += r.result.completed;
  j["completed_runs"] = completed;
  const auto sep = by_method(rows, o.methods, &StudyResult::mean_separation_mm);
  const auto con = by_method(rows, o.methods, &StudyResult::contact_percent);
  const auto pow = by_method(rows, o.methods, &StudyResult::mean_power_mW);
  nlohmann::ordered_json methods;
  for (std::size_t m = 0; m < o.methods.size(); ++m) {
    nlohmann::ordered_json e;
    e["n"] = sep[m].size();
    e["separation_mean_mm"] = stats::mean(sep[m]);
    e["separation_stdev_mm"] = stats::stdev(sep[m]);
    e["contact_mean_percent"] = stats::mean(con[m]);
    e["contact_stdev_percent"] = stats::stdev(con[m]);
    e["power_mean_mW"] = stats::mean(pow[m]);
    std::size_t negative = 0;
    for (double p : pow[m]) negative += p < 0;
    e["runs_with_negative_power"] = negative;
    methods[std::string(method_name(o.methods[m]))] = e;
  }
  j["methods"] = methods;
  bool all_nonempty = o.methods.size() >= 2;
  for (const auto& g : sep) all_nonempty = all_nonempty && !g.empty();
  if (all_nonempty && rows.size() > o.methods.size()) {
    for (const auto& [key, groups] : {std::pair{"separation", sep}, std::pair{"contact", con}}) {
      const stats::Anova a = stats::one_way_anova(groups);
      nlohmann::ordered_json an;
      an["F"] = a.f;
      an["df_between"] = a.df_between;
      an["df_within"] = a.df_within;
      an["p"] = a.p;
      nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
      for (const stats::TukeyPair& t : stats::tukey_hsd(groups)) {
        nlohmann::ordered_json pj;
        pj["a"] = std::string(method_name(o.methods[static_cast<std::size_t>(t.a)]));
        pj["b"] = std::string(method_name(o.methods[static_cast<std::size_t>(t.b)]));
        pj["diff"] = t.diff;
        pj["q"] = t.q;
        pj["p"] = t.p;
        pairs.push_back(pj);
      }
      nlohmann::ordered_json block;
      block["anova"] = an;
      block["tukey"] = pairs;
      j[key] = block;
    }
  }
  return j.dump(2) + "\n";
}

std::string report_md(const StudyOptions& o, const std::vector<StudyRow>& rows, const std::string& calibration_note) {
  const auto sep = by_method(rows, o.methods, &StudyResult::mean_separation_mm);
  const auto con = by_method(rows, o.methods, &StudyResult::contact_percent);
  const auto pow = by_method(rows, o.methods, &StudyResult::mean_power_mW);
  const bool paper = paper_methods(o.methods);
  std::ostringstream s;
  s << "# steadyhand study\n\n";
  s << o.participants << " simulated participants × " << o.pathways << " pathways × " << o.methods.size()
    << " methods = " << rows.size() << " runs; seed " << o.seed << ", deformation speed "
    << format_double(o.deformation_speed_mm_s) << " mm/s, θ = " << format_double(o.theta.value_or(0.4))
    << " rad. Paper values (Bowyer & Rodriguez y Baena, 7 human participants) in parentheses.\n\n";
  s << "## Calibration\n\n" << calibration_note << "\n\n";
  s << "## Table II: ring–pathway separation and contact percentage\n\n";
  s << "| | separation mean | separation stdev | contact mean | contact stdev | mean power |\n";
  s << "|---|---|---|---|---|---|\n";
  for (std::size_t m = 0; m < o.methods.size(); ++m) {
    s << "| " << method_name(o.methods[m]) << " | " << fmt("%.2f mm", stats::mean(sep[m]));
    const PaperRow* pr = nullptr;
    for (const PaperRow& r : kPaperTable2)
      if (r.m == o.methods[m]) pr = &r;
    if (pr) s << fmt(" (%.2f)", pr->sep_mean);
    s << " | " << fmt("%.2f mm", stats::stdev(sep[m]));
    if (pr) s << fmt(" (%.2f)", pr->sep_sd);
    s << " | " << fmt("%.1f %%", stats::mean(con[m]));
    if (pr) s << fmt(" (%.1f)", pr->contact_mean);
    s << " | " << fmt("%.1f %%", stats::stdev(con[m]));
    if (pr) s << fmt(" (%.1f)", pr->contact_sd);
    s << " | " << fmt("%.2f mW", stats::mean(pow[m])) << " |\n";
  }
  bool ok = o.methods.size() >= 2 && rows.size() > o.methods.size();
  for (const auto& g : sep) ok = ok && !g.empty();
  if (!ok) return s.str() + "\n(too few runs for the ANOVA and Tukey tests)\n";
  const stats::Anova as = stats::one_way_anova(sep), ac = stats::one_way_anova(con);
  s << "\n## One-way ANOVA\n\n";
  s << "| metric | F | df | p |\n|---|---|---|---|\n";
  s << "| separation | " << fmt("%.2f", as.f) << " | " << as.df_between << ", " << as.df_within << " | "
    << (as.p < 1e-300 ? std::string("< 1e-300") : fmt("%.3g", as.p)) << " |\n";
  s << "| contact | " << fmt("%.2f", ac.f) << " | " << ac.df_between << ", " << ac.df_within << " | "
    << (ac.p < 1e-300 ? std::string("< 1e-300") : fmt("%.3g", ac.p)) << " |\n";
  s << "\nThe paper found both significant at p < 1e-6.\n";
  s << "\n## Table III: Tukey HSD for ring–pathway separation, 95 % (**) and 90 % (*)\n\n";
  tukey_table(s, o.methods, stats::tukey_hsd(sep), paper ? &kPaperTable3 : nullptr);
  s << "\n## Table IV: Tukey HSD for contact percentage, 95 % (**) and 90 % (*)\n\n";
  tukey_table(s, o.methods, stats::tukey_hsd(con), paper ? &kPaperTable4 : nullptr);
  std::size_t negative = 0;
  for (const auto& g : pow)
    for (double p : g) negative += p < 0;
  std::size_t uc_runs = 0;
  for (std::size_t m = 0; m < o.methods.size(); ++m)
    if (o.methods[m] == Method::UC) uc_runs = pow[m].size();
  s << "\n## Mean power\n\nThe paper reports the mean power negative for every constrained test. Here " << negative
    << " of " << rows.size() - uc_runs << " constrained runs had negative mean power (UC renders nothing: 0).\n";
  s << "\nBox plots: separation.png, contact.png.\n";
  return s.str();
}

}  // namespace sh
