#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/hammer/recognized_action.h"

namespace heed {

// A block that slid without being lifted, briefly (HammerOptions::
// impulse_max_s): a bump, not a manipulation. Reported so the teacher can
// be asked whether it was meant.
struct ImpulseEvent {
  int block = -1;
  int begin_frame = 0;
  int end_frame = 0;          // the last frame it was moving
  double displacement_m = 0;  // how far it slid
  double duration_s = 0;      // how long it was moving
  // It had actions waiting (it would have made a move without the rule),
  // and which ("moveLeft(3)"), in lead order.
  bool had_actions = false;
  std::vector<std::string> dropped;
};

// What the recogniser says about one frame.
struct HammerFrame {
  int frame = 0;
  double t_s = 0;
  // Reported confidence (eq. 2, 0 under epsilon) of every model that
  // exists, by name ("placeRightOf(1,4)" -> 57).
  std::map<std::string, double> confidence;
  // Models updated this frame (their actor being manipulated, relevant at
  // this frame or not), and those of them whose prediction was correct.
  std::vector<std::string> updated;
  std::vector<std::string> correct;
  // Blocks being manipulated this frame.
  std::vector<int> manipulated;
  // The leader of eq. (3) with the highest reported confidence this frame
  // (empty when no updated model has a reported confidence), its
  // confidence and its conf_ratio.
  std::string leader;
  double leader_confidence = 0;
  double leader_conf_ratio = 0;
  // Actions added to actions() this frame (resolved pending actions are
  // inserted at their place in lead order, so they need not be the last
  // ones), and indices (at this frame) of earlier actions extended by a
  // continuation (a hesitation inside one move).
  std::vector<RecognizedAction> recorded;
  std::vector<int> extended;
  // Actions recognised but pending, after this frame, in lead order: their
  // blocks' relevance is not settled yet (docs/recognition.md). A pending
  // place shows its currently preferred reference. For display (greyed);
  // each ends up in `recorded` of a later frame or is dropped.
  std::vector<RecognizedAction> pending;
  // Candidates leading now (eq. 3) that are not accepted yet: waiting for
  // their block's manipulation episode to end or for shake_grace_s, and
  // passing, so far, the checks of Table I that can already be judged
  // (a move long enough, not settling, not the continuation of an earlier
  // move; a place rested at its spot, not a second place of one set-down).
  // A place shows its preferred tied reference. For display only (the live
  // view shows what is known as soon as it is known); no decision reads it.
  std::vector<RecognizedAction> leading;
  // Manipulated blocks whose models were not updated this frame because
  // they have not been relevant (gate_models).
  std::vector<int> gated;
  // Impulses (impulse_max_s) that ended this frame: their blocks' motions
  // recorded nothing.
  std::vector<ImpulseEvent> impulses;
};

}  // namespace heed
