#include "steadyhand/study/forms.hpp"

#include "steadyhand/base/fnv1a.hpp"
#include "steadyhand/engine/rng.hpp"

namespace sh {

const char* form_after_name(FormAfter a) noexcept {
  switch (a) {
    case FormAfter::TrainingRun:
      return "training-run";
    case FormAfter::TestRun:
      return "test-run";
    case FormAfter::TrainingBlock:
      return "training-block";
    case FormAfter::TestBlock:
      return "test-block";
  }
  return "test-run";
}

const std::vector<TlxScale>& tlx_scales() {
  // The NASA Task Load Index's rating scale definitions (Hart & Staveland 1988; NASA TLX paper
  // and pencil version): performance runs from "Perfect" to "Failure", the others low to high.
  static const std::vector<TlxScale> s = {
      {"mental", "Mental demand", "How mentally demanding was the task?", "Very low", "Very high"},
      {"physical", "Physical demand", "How physically demanding was the task?", "Very low", "Very high"},
      {"temporal", "Temporal demand", "How hurried or rushed was the pace of the task?", "Very low", "Very high"},
      {"performance", "Performance", "How successful were you in accomplishing what you were asked to do?", "Perfect",
       "Failure"},
      {"effort", "Effort", "How hard did you have to work to accomplish your level of performance?", "Very low",
       "Very high"},
      {"frustration", "Frustration", "How insecure, discouraged, irritated, stressed, and annoyed were you?",
       "Very low", "Very high"},
  };
  return s;
}

namespace {

void number_positions(std::vector<FormQuestion>& qs) {
  for (std::size_t i = 0; i < qs.size(); ++i) {
    qs[i].position = static_cast<int>(i) + 1;
    qs[i].count = static_cast<int>(qs.size());
  }
}

}  // namespace

std::vector<FormQuestion> consent_questions(const ParticipantForms& f) {
  if (f.consent.empty()) return {};
  FormQuestion q;
  q.form = "consent";
  q.item = "consent";
  q.title = "Consent";
  for (std::size_t a = 0; a <= f.consent.size();) {
    const std::size_t b = std::min(f.consent.find('\n', a), f.consent.size());
    q.lines.push_back(f.consent.substr(a, b - a));
    a = b + 1;
  }
  while (!q.lines.empty() && q.lines.back().empty()) q.lines.pop_back();
  q.options = {"I agree to take part", "I do not agree"};
  q.values = {"accepted", "declined"};
  // Nothing is chosen for the participant: the first option is the one to move away from.
  q.initial = 1;
  std::vector<FormQuestion> qs{q};
  number_positions(qs);
  return qs;
}

std::vector<FormQuestion> information_questions(const ParticipantForms& f) {
  std::vector<FormQuestion> qs;
  for (const ChoiceField& c : f.information) {
    FormQuestion q;
    q.form = "information";
    q.item = c.id;
    q.title = "About you";
    q.lines = {c.prompt};
    q.options = c.choices;
    q.values = c.choices;
    qs.push_back(std::move(q));
  }
  number_positions(qs);
  return qs;
}

std::vector<FormQuestion> questionnaire_questions(const Questionnaire& qn) {
  std::vector<FormQuestion> qs;
  for (const LikertItem& l : qn.likert) {
    FormQuestion q;
    q.form = qn.id;
    q.item = l.id;
    q.title = qn.title;
    q.lines = {l.prompt};
    q.scale = true;
    q.numeric = true;
    q.low = l.labels.front();
    q.high = l.labels.back();
    for (int p = 1; p <= l.points; ++p) {
      const bool named = static_cast<int>(l.labels.size()) == l.points;
      q.options.push_back(std::to_string(p) + (named ? "  " + l.labels[static_cast<std::size_t>(p - 1)] : ""));
      q.values.push_back(std::to_string(p));
    }
    q.initial = (l.points - 1) / 2;
    qs.push_back(std::move(q));
  }
  if (qn.nasa_tlx) {
    for (const TlxScale& s : tlx_scales()) {
      FormQuestion q;
      q.form = qn.id;
      q.item = s.id;
      q.title = qn.title + ": " + s.name;
      q.lines = {s.question};
      q.scale = true;
      q.numeric = true;
      q.low = s.low;
      q.high = s.high;
      for (int v = 0; v <= 100; v += 5) {
        q.options.push_back(std::to_string(v));
        q.values.push_back(std::to_string(v));
      }
      q.initial = 10;
      qs.push_back(std::move(q));
    }
  }
  if (qn.nasa_tlx && qn.tlx_weights) {
    const std::vector<TlxScale>& s = tlx_scales();
    for (std::size_t a = 0; a < s.size(); ++a)
      for (std::size_t b = a + 1; b < s.size(); ++b) {
        FormQuestion q;
        q.form = qn.id;
        q.item = std::string("pair_") + s[a].id + "_" + s[b].id;
        q.title = qn.title + ": which mattered more?";
        q.lines = {"Which of the two contributed more to the workload of the task?"};
        q.options = {s[a].name, s[b].name};
        q.values = {s[a].id, s[b].id};
        qs.push_back(std::move(q));
      }
  }
  number_positions(qs);
  return qs;
}

int scripted_answer(std::uint64_t seed, int enrolment, const FormQuestion& q, const std::string& after) {
  if (q.form == "consent") return 0;
  if (q.options.empty()) return 0;
  const std::uint64_t who = Rng::derive(seed, static_cast<std::uint64_t>(enrolment) + 0x464f524dULL);
  Rng rng(Rng::derive(who, fnv1a64(q.form + "|" + after + "|" + q.item)));
  const auto n = static_cast<std::uint64_t>(q.options.size());
  return static_cast<int>(rng.next_u64() % n);
}

}  // namespace sh
