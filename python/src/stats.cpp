// The study report's statistics from Python: the same C++ functions the report calls (study/
// within_subjects.hpp, study/stats.hpp), so that an analysis in Python gives the report's numbers.
#include "bindings.hpp"

#include "steadyhand/study/stats.hpp"
#include "steadyhand/study/within_subjects.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

namespace sh::python {

namespace {

using Rows = std::vector<std::vector<double>>;

// The layout checked as the report checks it, worded for Python.
void check_rows(const Rows& rows) {
  if (MaybeProblem e = stats::repeated_measures_problem(rows))
    throw pybind11::value_error("rows: " + e->message + " (expected subjects x conditions, one value a cell)");
}

void check_confidence(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw pybind11::value_error("confidence: expected a value in (0, 1), got " + std::to_string(confidence));
}

// The groups checked as the report's one-way ANOVA and Tukey's HSD need them, worded for Python.
void check_groups(const Rows& groups) {
  std::size_t n = 0;
  for (const auto& g : groups) {
    if (g.empty()) throw pybind11::value_error("groups: an empty group");
    for (double v : g)
      if (!std::isfinite(v)) throw pybind11::value_error("groups: a value that is not finite");
    n += g.size();
  }
  if (groups.size() < 2 || n <= groups.size())
    throw pybind11::value_error("groups: expected at least 2 groups and more values than groups");
}

pybind11::dict repeated_measures_anova(const Rows& rows) {
  check_rows(rows);
  const stats::RepeatedMeasuresAnova r = stats::repeated_measures_anova(rows);
  const stats::Sphericity& s = r.sphericity;
  pybind11::dict mauchly, gg, hf, d;
  mauchly["tested"] = s.tested;
  mauchly["W"] = s.w;
  mauchly["chi2"] = s.chi2;
  mauchly["df"] = s.df;
  mauchly["p"] = s.p;
  gg["epsilon"] = s.gg_epsilon;
  gg["p"] = r.gg_p;
  hf["epsilon"] = s.hf_epsilon;
  hf["uncapped"] = s.hf_uncapped;
  hf["p"] = r.hf_p;
  d["subjects"] = r.subjects;
  d["conditions"] = r.conditions;
  d["F"] = r.condition.f;
  d["df"] = pybind11::make_tuple(r.condition.df_between, r.condition.df_within);
  d["p"] = r.condition.p;
  d["partial_eta2"] = r.partial_eta2;
  d["ss_condition"] = r.ss_condition;
  d["ss_subjects"] = r.ss_subjects;
  d["ss_error"] = r.ss_error;
  d["mauchly"] = mauchly;
  d["greenhouse_geisser"] = gg;
  d["huynh_feldt"] = hf;
  return d;
}

pybind11::list paired_comparisons(const Rows& rows, double confidence) {
  check_rows(rows);
  check_confidence(confidence);
  pybind11::list out;
  for (const stats::PairedComparison& c : stats::paired_comparisons(rows, confidence)) {
    pybind11::dict d;
    d["a"] = c.a;
    d["b"] = c.b;
    d["n"] = c.n;
    d["diff"] = c.diff;
    d["lo"] = c.lo;
    d["hi"] = c.hi;
    d["t"] = c.t;
    d["df"] = c.df;
    d["p"] = c.p;
    d["p_holm"] = c.p_holm;
    d["d_z"] = c.d_z;
    out.append(d);
  }
  return out;
}

pybind11::list tukey_hsd(const Rows& groups, double confidence) {
  check_confidence(confidence);
  check_groups(groups);
  pybind11::list out;
  for (const stats::TukeyPair& t : stats::tukey_hsd(groups, confidence)) {
    pybind11::dict d;
    d["a"] = t.a;
    d["b"] = t.b;
    d["diff"] = t.diff;
    d["lo"] = t.lo;
    d["hi"] = t.hi;
    d["q"] = t.q;
    d["p"] = t.p;
    out.append(d);
  }
  return out;
}

pybind11::dict one_way_anova(const Rows& groups) {
  check_groups(groups);
  const stats::Anova a = stats::one_way_anova(groups);
  pybind11::dict d;
  d["F"] = a.f;
  d["df"] = pybind11::make_tuple(a.df_between, a.df_within);
  d["p"] = a.p;
  d["ms_between"] = a.ms_between;
  d["ms_within"] = a.ms_within;
  d["partial_eta2"] = stats::partial_eta_squared(a);
  return d;
}

std::vector<double> holm(const std::vector<double>& p) {
  for (double v : p)
    if (!(v >= 0.0 && v <= 1.0)) throw pybind11::value_error("p: expected p-values in [0, 1]");
  return stats::holm_adjust(p);
}

}  // namespace

void bind_stats(pybind11::module_& m) {
  using namespace pybind11::literals;
  m.def("repeated_measures_anova", &repeated_measures_anova, "rows"_a,
        "The study report's repeated-measures ANOVA: rows[i][j] is subject i's value under condition j (the report "
        "takes participant i's mean under method j). Returns a dict: subjects, conditions, F, df (k-1, (n-1)(k-1)), "
        "p, partial_eta2, ss_condition, ss_subjects, ss_error, mauchly (tested, W, chi2, df, p; W, chi2 and p NaN "
        "with fewer subjects than conditions - 1, tested False and W 1 with 2 conditions), greenhouse_geisser "
        "(epsilon, p) and huynh_feldt (epsilon, uncapped, p). ValueError for fewer than 2 subjects or conditions, "
        "rows of different lengths or a value that is not finite.");
  m.def("paired_comparisons", &paired_comparisons, "rows"_a, "confidence"_a = 0.95,
        "The report's paired comparisons of every two conditions (a < b) of `rows` (as repeated_measures_anova): "
        "one dict a pair with a, b, n, diff (mean of rows[:, b] - rows[:, a]), lo and hi (its `confidence` "
        "interval, unadjusted), t, df, p (two-sided, as scipy.stats.ttest_rel), p_holm (Holm over every pair) "
        "and d_z (diff / sd of the differences).");
  m.def("tukey_hsd", &tukey_hsd, "groups"_a, "confidence"_a = 0.95,
        "The report's Tukey HSD (Tukey-Kramer) of every two groups (a < b): one dict a pair with a, b, diff "
        "(mean of b minus mean of a), lo and hi (the `confidence` simultaneous interval), q (the studentised "
        "range) and p (adjusted). ValueError for fewer than 2 groups, an empty group or no more values than groups.");
  m.def("one_way_anova", &one_way_anova, "groups"_a,
        "The report's one-way ANOVA of the groups (each a list of values; the paper's: the counted runs of each "
        "method, as independent): a dict with F, df (k-1, N-k), p, ms_between, ms_within (the values' unit, "
        "squared) and partial_eta2 (eta squared). ValueError for fewer than 2 groups, an empty group or no more "
        "values than groups.");
  m.def("holm", &holm, "p"_a,
        "Holm's step-down adjustment of the p-values, in their order (as statsmodels' "
        "multipletests(method='holm')).");
}

}  // namespace sh::python
