#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/hammer/hammer.h"

namespace heed {

// When the recogniser asks the teacher instead of guessing (the paper leaves
// it to future work; docs/recognition.md, "Questions"). Each field names
// the doubt it governs.
struct QuestionOptions {
  // A move whose model led its runner-up by less than this fraction of its
  // own reported confidence barely led: asked (default 0.25).
  double move_margin_fraction = 0.25;
  // A place whose runner-up place of the same block read within this
  // fraction of its confidence (or above it, when the tie-break of Fig.
  // 5(d) chose it): the two readings are close, asked (default 0.25).
  double place_margin_fraction = 0.25;
  // ... unless the reading was chosen over the other by a rule the paper
  // gives a reason for (RecognizedAction::place_choice): a registered
  // reference, the other reference not relevant, or a spot nearer by at
  // least this much (m, default 0.01: a fifth of a block, beyond where a
  // careless set-down lands). Closer than that, by TRV or by id, it is asked.
  double place_doubt_gap_m = 0.01;
  // The relevance threshold of eq. (1) in use (RelevanceOptions::threshold;
  // default 10).
  double relevance_threshold = 10.0;
  // A block an action names (as actor or reference), not registered, whose
  // TRV never reached this multiple of the threshold was relevant only
  // just: asked whether it belongs to the task (default 3).
  double relevance_band = 3.0;
  // Ask about an impulse (a bump's slide, HammerOptions::impulse_max_s) of
  // a block that would otherwise have made an action (default true) ...
  bool ask_impulses = true;
  // ... when it moved at least this long: near the impulse limit it may
  // have been a deliberate push. A quick knock is not asked about
  // (s, default 0.45, with impulse_max_s 0.7).
  double bump_doubt_s = 0.45;
  // Ask about a carry that turns back: a horizontal move of a block whose
  // next action is the opposite horizontal move, with no lowering or place
  // between. A carry to a spot does not turn back; the weaker of the two is
  // more likely the wobble of a carry the hand hides (its track, bridged
  // over the hidden frames, turns back and forth) than a step of the task.
  // Asked about the weaker one (default true).
  bool ask_reversals = true;

  bool Check(std::string* error) const;
};

// One question. `readings` are the answers the teacher picks from; the
// recognised script keeps the first one's (the best reading) until the
// teacher answers.
struct Question {
  // "action" (a move that barely led), "place" (two close references),
  // "relevance" (a block near the threshold), "bump" (a motion that may
  // have been a bump), "reversal" (a carry that turned back).
  std::string kind;
  int begin_frame = 0;
  int end_frame = 0;
  // The step of the script concerned (index into the actions), or -1.
  int step = -1;
  // The block concerned (relevance and bump questions), or -1.
  int block = -1;
  std::vector<std::string> readings;
  std::string why;
};

// The questions about a recognised demonstration: its actions, the
// impulses HAMMER dropped, the highest TRV each block reached and the
// registered blocks. In order of their first frame.
std::vector<Question> AskQuestions(const std::vector<RecognizedAction>& actions,
                                   const std::vector<ImpulseEvent>& impulses,
                                   const std::map<int, double>& peak_trv, const std::vector<int>& registered,
                                   const QuestionOptions& options = {});

// {"kind": "place", "frames": [b, e], "step": 6, "readings": ["placeRightOf(1,4)",
//  "placeLeftOf(1,3)"], "why": "..."}; "block" instead of (or beside)
// "step" where a block is concerned.
nlohmann::json QuestionToJson(const Question& question);
// Error (false, with a message naming the field) on a malformed question.
bool QuestionFromJson(const nlohmann::json& j, Question* question, std::string* error);

}  // namespace heed
