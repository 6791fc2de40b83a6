#pragma once
/// An experiment's protocol (the paper's section III-B, or any other in the same format): the
/// instructions, a training block, the test block (every pathway × every method once), the order
/// of the test runs, blinding, breaks and time-outs, read from a TOML file
/// (assets/protocols/paper.toml documents every key), and the runs it draws for one participant.
///
/// How the test block is ordered, for enrolment number e (≥ 0, given when the participant starts):
/// - Random (the paper): the whole block (pathways × methods, canonical order pathway-major) is
///   shuffled with a Fisher–Yates shuffle on Rng(Rng::derive(seed, e)) (engine/rng.hpp: the same
///   order on every machine; never std::*_distribution).
/// - Williams: the participant's row is williams_design(methods)[e % rows] (williams.hpp). The
///   methods come in periods, in that row's order; within each period the pathways come in a
///   seeded random order (one generator, Rng(Rng::derive(seed, e)), shuffling period after
///   period). Carry-over between methods therefore happens only at period boundaries, and over
///   `rows` consecutive enrolment numbers every method is equally often in each period and every
///   ordered pair of distinct methods is adjacent equally often (first-order carry-over balance).
#include "steadyhand/constraints/method.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sh {

enum class OrderMode : std::uint8_t { Random, Williams };

/// "random" or "williams".
std::string_view order_mode_name(OrderMode m) noexcept;

/// The keyword of a pathway that means the shipped practice pathway, <assets>/pathways/practice.toml.
inline constexpr std::string_view kPracticePathway = "practice";

struct TrainingBlock {
  /// As SessionOptions::pathway: a built-in number "1".."6", or a pathway file (relative paths
  /// resolved against the protocol file's folder, absolute after loading), or "practice": the
  /// shipped practice pathway (assets/pathways/practice.toml; see protocol_pathway_file).
  std::string pathway = std::string(kPracticePathway);
  Method method = Method::UC;
  /// Practice by count (≥ 0) or by time: `seconds` of run time, the practice run repeated until
  /// it has passed (0 = by count). At most one of runs/seconds is > 0; both 0: no training.
  int runs = 0;
  double seconds = 0.0;
  double timeout_s = 60.0;  ///< each practice run's time-out, s (> 0)
};

struct TestBlock {
  /// e.g. {"1","2","3","4","5","6"} (each as TrainingBlock::pathway). No duplicates.
  std::vector<std::string> pathways;
  /// e.g. UC, DFC3T, DFC3R, FC6, DFC6: the protocol lists them, so a later method changes the
  /// file, not the code. No duplicates.
  std::vector<Method> methods;
  double timeout_s = 180.0;  ///< each test run's time-out, s (> 0)
};

struct Protocol {
  std::string name;          ///< [A-Za-z0-9_-]{1,64}; the session folder's name
  std::string title;         ///< for people; may be empty
  std::string instructions;  ///< shown to the participant before the first run (multi-line)
  TrainingBlock training;
  TestBlock test;
  OrderMode order = OrderMode::Random;
  std::uint64_t seed = 1;    ///< the random order's seed (with the enrolment number)
  bool blind = true;         ///< hide the method from the participant
  int break_every = 0;       ///< a break after every N runs (test block), 0 = none
  double break_s = 60.0;     ///< the break's countdown, s (the operator may skip it)
  double countdown_s = 3.0;  ///< before each run, s
  std::string hash;          ///< 16 hex digits: FNV-1a 64 of the file's bytes (base/number_format hex64)
  std::string path;          ///< the file it was loaded from
};

/// FNV-1a 64 of the bytes as 16 lower-case hex digits (Protocol::hash).
std::string protocol_hash(std::string_view bytes);

/// Parses a protocol (TOML). `name` is the file's name in messages, and its folder resolves
/// relative pathway files. Unknown key, wrong type, bad value or a missing required key (name,
/// test.pathways, test.methods): InputError "FILE:LINE: key 'k': problem" (a missing key: line 1).
Protocol parse_protocol(std::string_view text, const std::string& name);
/// read_text_file with the settings cap, then parse_protocol.
Protocol load_protocol(const std::string& path);

/// The pathway file a protocol's pathway names, for SessionOptions::pathway: "practice" becomes
/// <assets>/pathways/practice.toml; anything else (a built-in number or a file) is returned as it is.
std::string protocol_pathway_file(const std::string& pathway, const std::string& assets);

/// One run as drawn.
struct ScheduledRun {
  std::string block;  ///< "training" or "test"
  int index = 0;      ///< 1-based position in its block
  std::string pathway;
  Method method = Method::UC;
  double timeout_s = 0.0;
};

/// The training runs (by count: that many; by time: one, the runner repeats it) then the test
/// block: every pathway × every method once, in the order of the protocol's mode for this
/// enrolment number (≥ 0, checked where it is given; ProgramError otherwise).
std::vector<ScheduledRun> draw_schedule(const Protocol& p, int enrolment);
/// The test block alone.
std::vector<ScheduledRun> draw_test_order(const Protocol& p, int enrolment);

/// Whether a break comes after `done` test runs of a block of `total`: after every break_every
/// runs, never after the last one (nor with break_every = 0).
bool break_after(const Protocol& p, int done, int total) noexcept;

}  // namespace sh
