#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include "engine/hammer/hammer.h"
#include "engine/perception/world_state.h"
#include "engine/relevance/relevance_frame.h"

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
  // reference, the other reference not relevant, the set-down aligned
  // beside this reference only (PlaceRule::kSetDown), or a spot nearer by at
  // least this much (m, default 0.01: a fifth of a block, beyond where a
  // careless set-down lands). Closer than that, by TRV or by id, it is asked.
  double place_doubt_gap_m = 0.01;
  // The relevance threshold of eq. (1) in use (RelevanceOptions::threshold;
  // default 10).
  double relevance_threshold = 10.0;
  // A block an action names (as actor or reference), not registered, whose
  // TRV never reached this multiple of the threshold was relevant only
  // just: asked whether it belongs to the task (default 3). A reference the
  // set-down credited (PlaceRule::kSetDown) is not asked about: its TRV is
  // not what named it.
  double relevance_band = 3.0;
  // ... unless the step moves the block and, over its manipulation, the
  // block went farther along the table than a knock moves one (m, default
  // 0.08, RelevanceOptions::knock_reach_m; the format's bump at most 6 cm).
  // The TRV form credits a brief motion little (persist_s), so a slide of
  // 10-13 cm or a quick lift and carry ends with its TRV at 2-3 times the
  // threshold (measured on the novel set's tune traces: 20 and 28 against
  // 10), though nothing but a deliberate hand moves a block that far.
  double knock_reach_m = 0.08;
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
  // ... when the opposite move began within this long of the first one's
  // end. A carry turns back within its manipulation, while the hand holds
  // the block; a block that then lay still for longer than a teacher's
  // hesitation (0.2-0.8 s) and the rest that ends a manipulation (0.8 s,
  // HammerOptions::rest_s) was let go and taken up again, and moving it
  // back is a new step: a slide one way, a release and a slide back
  // (measured on the novel set's tune traces: 11-12 s between such
  // slides) (s, default 2.0).
  double turn_back_gap_s = 2.0;

  // The doubts below read what the recogniser saw of each block over an
  // action (QuestionEvidence); without it they ask nothing.
  //
  // Perception: a lift or lowering whose block one camera saw more than
  // one_camera_lift_m above the table (m, default 0.02, a deliberate lift
  // as RelevanceOptions::deliberate_lift_m) while no two-camera sighting
  // within two_camera_confirm_s of the move did (s, default 10, the lagged
  // recogniser's look-ahead): the vertical motion rests on one camera's
  // depth, which a slide under the hand also gives ...
  double one_camera_lift_m = 0.02;
  double two_camera_confirm_s = 10.0;
  // ... unless that camera's lines tell which it was. Both cameras saw the
  // block at rest on the table before the manipulation and after it, and
  // the teacher's path between runs straight (a lift, a carry and a
  // lowering, or a slide). A block lifted stays over that path, and its
  // camera's line meets the table beyond it, away from the camera; a block
  // slid is on the table, where its line meets it, on the path, while its
  // one-camera position hangs off it towards the camera. When the one-camera
  // positions lie nearer the path than the lines' table points, by this
  // much (median over the sightings above the table), the lift is what the
  // camera saw, and nothing is asked (m, default 0.01; on the recorded
  // tracks two one-camera slides had their table points a median 0-0.8 cm
  // from the path and their positions 2.5-2.7 cm, four one-camera lifts
  // and lowerings their positions 0.2-3 cm and their table points
  // 3.9-10.5 cm). Without lines it is asked as above.
  double lift_path_margin_m = 0.01;
  // ... or whose one-camera position jumped by more than this from one
  // frame to the next while the action lasted: a tag-pose flip, not motion
  // (m, default 0.03; a hand moves a block < 2 cm a frame at 0.5 m/s).
  double depth_jump_m = 0.03;
  // Relevance: the actor became relevant only this long after the action
  // ended (the look-ahead kept it; a TRV that rose that late may be the
  // arm's, not the block's) (s, default 3.0; the slowest lift's TRV, a
  // hand hiding the block, rises within 2 s of its end on the development
  // traces).
  double late_relevance_s = 3.0;
  // HAMMER: a move whose model's running confidence (eq. 2) peaked under
  // this multiple of epsilon barely rose (default 2).
  double epsilon_band = 2.0;
  double epsilon = 10.0;  // HammerOptions::epsilon
  // A lift that begins within this long after the same block's lowering,
  // with no place between: a move straight after its opposite (the hand
  // letting go, a bob), asked (s, default 1.5).
  double reversal_gap_s = 1.5;
  // Sequence: a block set down with no place whose centre rests within
  // this distance (horizontally) of the spot beside another block (the
  // spec's gap, 0.02 m): a place may be missing (m, default 0.02, under
  // the forward model's proximity band of 0.025 m so a free spot that
  // merely comes near a block is not asked).
  double missing_place_m = 0.02;
  double place_gap_m = 0.02;  // ForwardModelOptions::place_gap_m

  bool Check(std::string* error) const;
};

// What the recogniser saw of each block, frame by frame, as HAMMER was fed
// it (after the stale-gap bridge and the lag): what the questions about
// perception, relevance and the sequence read. Filled by the lagged
// recogniser; never simulator truth.
class QuestionEvidence {
 public:
  struct Sighting {
    int frame = 0;
    int seen_by = 0;
    bool stale = false;
    bool interpolated = false;
    bool relevant = false;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    // Seen by one camera: that camera's line through it (unit; zero
    // otherwise, TrackedBlock::single_camera_line).
    Eigen::Vector3d line = Eigen::Vector3d::Zero();
  };
  void Add(const WorldState& world, const RelevanceFrame& relevance);
  // The block's sightings in frame order (empty when never listed).
  const std::vector<Sighting>& Of(int block) const;
  double SizeOf(int block) const;
  std::vector<int> blocks() const;
  // Frames per second of what was added (30 before two frames).
  double fps() const;

 private:
  int first_frame_ = -1, last_frame_ = -1;
  double first_t_s_ = 0, last_t_s_ = 0;
  std::map<int, std::vector<Sighting>> sightings_;
  std::map<int, double> size_m_;
};

// One question. `readings` are the answers the teacher picks from; the
// recognised script keeps the first one's (the best reading) until the
// teacher answers.
struct Question {
  // "action" (a move that barely led, or whose model barely rose), "place"
  // (two close references), "relevance" (a block near the threshold, or
  // relevant only late), "bump" (a motion that may have been a bump),
  // "reversal" (a carry that turned back, a lift straight after a
  // lowering), "perception" (a motion hidden, seen by one camera, or with
  // a depth jump), "sequence" (a lift with no carry or lowering after it, a
  // lowering with no lift before it, a set-down beside a block with no
  // place).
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
                                   const QuestionOptions& options = {},
                                   const QuestionEvidence* evidence = nullptr);

// {"kind": "place", "frames": [b, e], "step": 6, "readings": ["placeRightOf(1,4)",
//  "placeLeftOf(1,3)"], "why": "..."}; "block" instead of (or beside)
// "step" where a block is concerned.
nlohmann::json QuestionToJson(const Question& question);
// Error (false, with a message naming the field) on a malformed question.
bool QuestionFromJson(const nlohmann::json& j, Question* question, std::string* error);

}  // namespace heed
