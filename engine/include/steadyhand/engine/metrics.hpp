#pragma once
/// The measures of the paper's section IV, accumulated over the ticks of a traversal.
#include <array>
#include <cstddef>
#include <cstdint>

namespace sh {

/// Running totals over the ticks of the traversal (phase Running). Units in the names.
///
/// Separation is the minimum ring–wire surface distance (Bullet), capped at the measured range.
/// A ring that is off the wire — the centreline outside its hole, which a real ring can only reach
/// by the wire passing through it — counts as in contact with separation 0, as the paper's
/// "completely pushed through the pathway" runs did (UC: 0.14 mm mean separation at 82 % contact).
struct Metrics {
  std::uint64_t traversal_ticks = 0;  ///< ticks while running
  std::uint64_t contact_ticks = 0;    ///< of those, ticks with the ring touching the wire
  std::uint64_t fault_ticks = 0;      ///< ticks whose input was not finite (wrench zeroed)
  double separation_sum_mm = 0.0;     ///< Σ separation (each capped at the measured range)
  double power_sum_mW = 0.0;          ///< Σ P_k, power delivered to the tool
  double energy_absorbed_mJ = 0.0;    ///< −Σ P_k Δt: energy the constraint took from the user
  double path_length_mm = 0.0;        ///< Σ ‖Δx‖ of the tool
  double peak_force_N = 0.0;
  double peak_torque_Nmm = 0.0;
  double completion_s = -1.0;  ///< time from the start of the run to completion; −1 if not

  /// Mean ring–pathway separation over the traversal, mm (0 with no traversal).
  double mean_separation_mm() const noexcept {
    return traversal_ticks ? separation_sum_mm / static_cast<double>(traversal_ticks) : 0.0;
  }
  /// Percentage of traversal ticks in contact.
  double contact_percent() const noexcept {
    return traversal_ticks ? 100.0 * static_cast<double>(contact_ticks) / static_cast<double>(traversal_ticks) : 0.0;
  }
  /// Mean power delivered to the tool over the traversal, mW (negative: absorbed).
  double mean_power_mW() const noexcept {
    return traversal_ticks ? power_sum_mW / static_cast<double>(traversal_ticks) : 0.0;
  }
};

/// The five measures a run's summary keeps (the recording's summary record, the study's rows and
/// runs.csv): the paper's Table II pair, the power and energy, and the completion time.
struct MetricSummary {
  double mean_separation_mm = 0.0;  ///< mean ring–pathway separation over the traversal, mm
  double contact_percent = 0.0;     ///< traversal ticks in contact, %
  double mean_power_mW = 0.0;       ///< mean power delivered to the tool, mW (negative: absorbed)
  double energy_absorbed_mJ = 0.0;  ///< energy the constraint took from the user, mJ
  double completion_s = -1.0;       ///< time to completion, s; −1 if not completed

  bool operator==(const MetricSummary&) const = default;
};

/// One measure of Metrics as every writer names it: `run --json`, the recording's summary,
/// runs.csv, the Python module's dicts.
struct MetricField {
  const char* key;   ///< the name in every output
  const char* unit;  ///< "ticks", "mm", "%", "mW", "mJ", "N", "N·mm", "s"
  /// The value of a real measure (nullptr for a count).
  double (*real)(const Metrics&) noexcept = nullptr;
  /// The value of a count (nullptr for a real measure).
  std::uint64_t (*count)(const Metrics&) noexcept = nullptr;
  /// Where MetricSummary keeps it; nullptr when a summary does not.
  double MetricSummary::*summary = nullptr;
  /// Its place among the measures of `run --json` (an order its users read); −1: not written.
  int run_json = -1;
  /// A negative value means "none" (`run --json` writes null).
  bool negative_is_none = false;
};

/// Every measure, in the order of the Python module's metrics dict; the MetricSummary ones in the
/// order of the summary record and runs.csv.
inline constexpr std::array<MetricField, 11> kMetricFields = {{
    {.key = "traversal_ticks",
     .unit = "ticks",
     .count = [](const Metrics& m) noexcept { return m.traversal_ticks; },
     .run_json = 1},
    {.key = "contact_ticks", .unit = "ticks", .count = [](const Metrics& m) noexcept { return m.contact_ticks; }},
    {.key = "fault_ticks",
     .unit = "ticks",
     .count = [](const Metrics& m) noexcept { return m.fault_ticks; },
     .run_json = 9},
    {.key = "mean_separation_mm",
     .unit = "mm",
     .real = [](const Metrics& m) noexcept { return m.mean_separation_mm(); },
     .summary = &MetricSummary::mean_separation_mm,
     .run_json = 2},
    {.key = "contact_percent",
     .unit = "%",
     .real = [](const Metrics& m) noexcept { return m.contact_percent(); },
     .summary = &MetricSummary::contact_percent,
     .run_json = 3},
    {.key = "mean_power_mW",
     .unit = "mW",
     .real = [](const Metrics& m) noexcept { return m.mean_power_mW(); },
     .summary = &MetricSummary::mean_power_mW,
     .run_json = 4},
    {.key = "energy_absorbed_mJ",
     .unit = "mJ",
     .real = [](const Metrics& m) noexcept { return m.energy_absorbed_mJ; },
     .summary = &MetricSummary::energy_absorbed_mJ,
     .run_json = 5},
    {.key = "path_length_mm",
     .unit = "mm",
     .real = [](const Metrics& m) noexcept { return m.path_length_mm; },
     .run_json = 6},
    {.key = "peak_force_N",
     .unit = "N",
     .real = [](const Metrics& m) noexcept { return m.peak_force_N; },
     .run_json = 7},
    {.key = "peak_torque_Nmm",
     .unit = "N·mm",
     .real = [](const Metrics& m) noexcept { return m.peak_torque_Nmm; },
     .run_json = 8},
    {.key = "completion_s",
     .unit = "s",
     .real = [](const Metrics& m) noexcept { return m.completion_s; },
     .summary = &MetricSummary::completion_s,
     .run_json = 0,
     .negative_is_none = true},
}};

/// Calls `f` with the field's value in `m`: a std::uint64_t for a count, a double otherwise.
template <class F>
decltype(auto) visit_metric(const MetricField& field, const Metrics& m, F&& f) {
  return field.count ? f(field.count(m)) : f(field.real(m));
}

/// The fields of `run --json`, in its order.
constexpr std::array<const MetricField*, 10> run_json_metric_fields() noexcept {
  std::array<const MetricField*, 10> out{};
  for (const MetricField& f : kMetricFields)
    if (f.run_json >= 0) out[static_cast<std::size_t>(f.run_json)] = &f;
  return out;
}
static_assert(
    [] {
      for (const MetricField* f : run_json_metric_fields())
        if (!f) return false;
      return true;
    }(),
    "every place of run --json has its field");

/// The summary of `m`: every field with a MetricSummary place.
inline MetricSummary metric_summary(const Metrics& m) noexcept {
  MetricSummary s;
  for (const MetricField& f : kMetricFields)
    if (f.summary) s.*f.summary = f.real(m);
  return s;
}

}  // namespace sh
