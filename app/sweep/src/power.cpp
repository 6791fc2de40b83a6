#include "steadyhand/sweep/power.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/fnv1a.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/study/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace sh {

namespace {

// Wilson's score interval at 95 % for `k` of `n`.
void wilson(int k, int n, double& lo, double& hi) {
  constexpr double z = 1.959963984540054;
  const double p = static_cast<double>(k) / n, nn = static_cast<double>(n);
  const double d = 1.0 + z * z / nn;
  const double c = (p + z * z / (2.0 * nn)) / d;
  const double h = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / d;
  lo = std::max(0.0, c - h);
  hi = std::min(1.0, c + h);
}

std::string comparison_name(const PowerComparison& c) {
  return std::string(method_name(c.better)) + " vs " + std::string(method_name(c.worse));
}

std::string pct(double v) {
  char t[32];
  std::snprintf(t, sizeof t, "%.0f", 100.0 * v);
  return t;
}

// One cell's runs by participant and method: the counted runs' values of each metric.
struct Pool {
  std::vector<Method> methods;
  // [participant][method] -> (separations, contacts)
  std::vector<std::vector<std::pair<std::vector<double>, std::vector<double>>>> by;
};

Pool pool_of(const SweepTableCell& c) {
  Pool p;
  p.methods = report_methods(c.runs);
  std::map<std::string, std::size_t> index;
  std::vector<std::string> order;
  for (const ReportRun& r : c.runs) {
    if (!counts_in_statistics(r)) continue;
    auto [it, added] = index.try_emplace(r.participant, p.by.size());
    if (added) p.by.emplace_back(p.methods.size());
    const auto m =
        static_cast<std::size_t>(std::find(p.methods.begin(), p.methods.end(), r.method) - p.methods.begin());
    p.by[it->second][m].first.push_back(r.result.mean_separation_mm);
    p.by[it->second][m].second.push_back(r.result.contact_percent);
  }
  // Only participants with runs of every method can be drawn.
  std::erase_if(p.by, [](const auto& ms) {
    return std::any_of(ms.begin(), ms.end(), [](const auto& v) { return v.first.empty(); });
  });
  return p;
}

bool is_paper_method(Method m) {
  return m == Method::UC || m == Method::DFC3T || m == Method::DFC3R || m == Method::FC6 || m == Method::DFC6;
}

}  // namespace

double TukeyCritical::at(int k, double df) {
  const auto key = std::make_pair(k, df);
  const auto it = q_.find(key);
  if (it != q_.end()) return it->second;
  return q_.emplace(key, stats::qtukey(1.0 - alpha_, k, df)).first->second;
}

bool paper_analysis_finds(const std::vector<std::vector<double>>& groups, std::size_t better, std::size_t worse,
                          bool larger_is_better, TukeyCritical& critical) {
  const stats::Anova a = stats::one_way_anova(groups);
  if (!(a.p < critical.alpha())) return false;
  const std::vector<double>&gb = groups[better], &gw = groups[worse];
  const double d = stats::mean(gb) - stats::mean(gw);
  if (larger_is_better ? !(d > 0) : !(d < 0)) return false;
  // Tukey-Kramer's q of the pair (as stats::tukey_hsd computes it) against the critical value:
  // p < alpha exactly when q exceeds the 1 - alpha quantile of the studentised range.
  const double se =
      std::sqrt(0.5 * a.ms_within * (1.0 / static_cast<double>(gb.size()) + 1.0 / static_cast<double>(gw.size())));
  const double q = se > 0 ? std::fabs(d) / se : std::numeric_limits<double>::infinity();
  return q > critical.at(static_cast<int>(groups.size()), a.df_within);
}

std::vector<PowerEstimate> sweep_power(const SweepTable& t) {
  const PowerSettings& ps = t.folder.power;
  std::vector<PowerEstimate> out;
  for (const SweepTableCell& c : t.cells) {
    const Pool pool = pool_of(c);
    TukeyCritical critical(ps.alpha);
    if (pool.by.size() < static_cast<std::size_t>(ps.participants.back()))
      throw InputError("cells/" + c.name, "has " + std::to_string(pool.by.size()) +
                                              " participants with runs of every method, fewer than the largest N (" +
                                              std::to_string(ps.participants.back()) + ")");
    const auto at = [&](Method m) {
      return static_cast<std::size_t>(std::find(pool.methods.begin(), pool.methods.end(), m) - pool.methods.begin());
    };
    std::vector<PowerComparison> comparisons;
    for (const PowerComparison& k : kPowerComparisons)
      if (at(k.better) < pool.methods.size() && at(k.worse) < pool.methods.size()) comparisons.push_back(k);
    // found[comparison][metric][N index]
    std::vector<std::vector<std::vector<int>>> hits(
        comparisons.size(), std::vector<std::vector<int>>(2, std::vector<int>(ps.participants.size())));
    for (std::size_t ni = 0; ni < ps.participants.size(); ++ni) {
      const int n = ps.participants[ni];
      Rng rng(ps.seed ^ fnv1a64(c.name) ^ (0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(n)));
      std::vector<std::size_t> ids(pool.by.size());
      for (int rep = 0; rep < ps.replications; ++rep) {
        for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
        // The first n of a partial Fisher–Yates shuffle: n participants without replacement.
        for (int i = 0; i < n; ++i) {
          const std::size_t left = ids.size() - static_cast<std::size_t>(i);
          const std::size_t j =
              static_cast<std::size_t>(i) + static_cast<std::size_t>(rng.uniform() * static_cast<double>(left));
          std::swap(ids[static_cast<std::size_t>(i)], ids[std::min(j, ids.size() - 1)]);
        }
        for (int metric = 0; metric < 2; ++metric) {
          std::vector<std::vector<double>> groups(pool.methods.size());
          for (int i = 0; i < n; ++i)
            for (std::size_t m = 0; m < pool.methods.size(); ++m) {
              const auto& v = metric == 0 ? pool.by[ids[static_cast<std::size_t>(i)]][m].first
                                          : pool.by[ids[static_cast<std::size_t>(i)]][m].second;
              groups[m].insert(groups[m].end(), v.begin(), v.end());
            }
          for (std::size_t k = 0; k < comparisons.size(); ++k) {
            // The paper's analysis is over its five methods; a comparison with another method
            // (DFC6C) adds that one to them.
            std::vector<std::vector<double>> analysed;
            std::size_t better = 0, worse = 0;
            for (std::size_t m = 0; m < pool.methods.size(); ++m) {
              const Method mm = pool.methods[m];
              if (!is_paper_method(mm) && mm != comparisons[k].better && mm != comparisons[k].worse) continue;
              if (mm == comparisons[k].better) better = analysed.size();
              if (mm == comparisons[k].worse) worse = analysed.size();
              analysed.push_back(groups[m]);
            }
            if (paper_analysis_finds(analysed, better, worse, metric == 0, critical))
              ++hits[k][static_cast<std::size_t>(metric)][ni];
          }
        }
      }
    }
    for (std::size_t k = 0; k < comparisons.size(); ++k)
      for (int metric = 0; metric < 2; ++metric)
        for (std::size_t ni = 0; ni < ps.participants.size(); ++ni) {
          PowerEstimate e;
          e.cell = c.name;
          e.comparison = comparisons[k];
          e.separation = metric == 0;
          e.participants = ps.participants[ni];
          e.found = hits[k][static_cast<std::size_t>(metric)][ni];
          e.replications = ps.replications;
          e.power = static_cast<double>(e.found) / e.replications;
          wilson(e.found, e.replications, e.low, e.high);
          out.push_back(e);
        }
  }
  return out;
}

std::string sweep_power_csv(const std::vector<PowerEstimate>& e) {
  std::string s = "cell,comparison,metric,participants,found,replications,power,power_low,power_high\n";
  for (const PowerEstimate& x : e)
    s += x.cell + "," + std::string(method_name(x.comparison.better)) + "-" +
         std::string(method_name(x.comparison.worse)) + "," + (x.separation ? "separation" : "contact") + "," +
         std::to_string(x.participants) + "," + std::to_string(x.found) + "," + std::to_string(x.replications) + "," +
         format_double(x.power) + "," + format_double(x.low) + "," + format_double(x.high) + "\n";
  return s;
}

std::string sweep_power_markdown(const SweepTable& t, const std::vector<PowerEstimate>& e) {
  const PowerSettings& ps = t.folder.power;
  std::string md = "## Power\n\n";
  md +=
      "How often the paper's analysis (one-way ANOVA over the paper's methods the cell ran, with DFC6C added "
      "for its own comparison, then Tukey's HSD, both at alpha " +
      format_double(ps.alpha) + ", with the predicted sign) finds each comparison with N participants drawn from " +
      "each cell's pool of simulated participants, in " + std::to_string(ps.replications) +
      " replications (power %, [95 % Wilson interval]). Drawn without replacement from a finite pool: when N " +
      "nears the pool's size the replications share participants, and the power is that of this pool.\n\n";
  std::vector<std::string> cells;
  for (const SweepTableCell& c : t.cells) cells.push_back(c.name);
  for (const PowerComparison& k : kPowerComparisons)
    for (int metric = 0; metric < 2; ++metric) {
      std::vector<const PowerEstimate*> rows;
      for (const PowerEstimate& x : e)
        if (x.comparison.better == k.better && x.comparison.worse == k.worse && x.separation == (metric == 0))
          rows.push_back(&x);
      if (rows.empty()) continue;
      md += "### " + comparison_name(k) + ", " + (metric == 0 ? "separation" : "contact") + "\n\n| N |";
      for (const std::string& c : cells) md += " " + c + " |";
      md += " range |\n|---|";
      for (std::size_t i = 0; i <= cells.size(); ++i) md += "---|";
      md += "\n";
      for (int n : ps.participants) {
        md += "| " + std::to_string(n) + " |";
        double lo = 1.0, hi = 0.0;
        for (const std::string& c : cells) {
          const auto it = std::find_if(rows.begin(), rows.end(),
                                       [&](const PowerEstimate* x) { return x->cell == c && x->participants == n; });
          if (it == rows.end()) {
            md += " – |";
            continue;
          }
          md += " " + pct((*it)->power) + " [" + pct((*it)->low) + ", " + pct((*it)->high) + "] |";
          lo = std::min(lo, (*it)->power);
          hi = std::max(hi, (*it)->power);
        }
        md += " " + pct(lo) + "–" + pct(hi) + " |\n";
      }
      md += "\nSmallest N reaching " + pct(ps.target) + " %:";
      for (const std::string& c : cells) {
        std::string found = "none up to " + std::to_string(ps.participants.back());
        for (int n : ps.participants) {
          const auto it = std::find_if(rows.begin(), rows.end(),
                                       [&](const PowerEstimate* x) { return x->cell == c && x->participants == n; });
          if (it != rows.end() && (*it)->power >= ps.target) {
            found = std::to_string(n);
            break;
          }
        }
        md += " " + c + " " + found + ";";
      }
      md.back() = '.';
      md += "\n\n";
    }
  return md;
}

}  // namespace sh
