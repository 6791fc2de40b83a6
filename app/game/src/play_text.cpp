#include "steadyhand/game/play_text.hpp"

#include "steadyhand/base/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sh {

std::string hud_status(GameState state, bool paused) {
  if (paused) return "PAUSED";
  if (state == GameState::Menu) return "MENU";
  if (state == GameState::Countdown) return "GET READY";
  return "";
}

std::vector<std::string> menu_lines(const MenuText& m) {
  std::vector<std::string> lines = {
      "pathway   <  " + std::to_string(m.pathway) + ": " + m.pathway_name + "  >   (Left/Right)",
      "method    <  " + m.method + "  >   (Up/Down, B: blind)", "device    <  " + m.device + "  >   (D / S)", "",
      "Enter: start      H: help      Esc: quit"};
  if (!m.message.empty()) lines.push_back("! " + m.message);
  return lines;
}

std::string countdown_banner(double left_s) {
  return std::to_string(static_cast<int>(std::ceil(std::max(left_s, 0.001))));
}

std::string results_title(const ResultsText& r) {
  return r.completed ? "Completed in " + fmt("%.2f s", r.metrics.completion_s) : "Timed out";
}

std::vector<std::string> results_lines(const ResultsText& r) {
  const Metrics& m = r.metrics;
  return {"method            " + r.method,
          "device            " + r.device,
          "mean separation   " + fmt("%.2f mm", m.mean_separation_mm()),
          "contact           " + fmt("%.1f %%", m.contact_percent()),
          "mean power        " + fmt("%.3f mW", m.mean_power_mW()),
          "energy absorbed   " + fmt("%.2f mJ", m.energy_absorbed_mJ),
          "peak force        " + fmt("%.2f N", m.peak_force_N),
          "",
          r.recorded ? "recorded  " + r.recording : "not recorded (--no-record)",
          "",
          "R: again      M: menu      Esc: quit"};
}

std::string missed_deadlines_text(std::uint64_t missed) { return std::to_string(missed) + " deadlines"; }

}  // namespace sh
