#pragma once

#include <deque>
#include <map>
#include <set>
#include <vector>

#include "engine/hammer/hammer.h"
#include "engine/hammer/questions.h"
#include "engine/perception/stale_gap_bridge.h"
#include "engine/perception/world_state.h"
#include "engine/relevance/relevance_frame.h"

namespace heed {

// The recognition half of the pipeline: HAMMER (eq. 2-3) running
// gap_bridge.lag_frames behind perception, so that a block hidden while it
// moved has the hidden part of its track filled in before it is judged.
// HAMMER is told which blocks are relevant at any frame of the lag window,
// since by the time it decides a frame those frames have been seen.
// The live pipeline and the replay of a recorded session both use this one
// object, so a replay recognises exactly what the live run did.
class LaggedRecognizer {
 public:
  LaggedRecognizer(const StaleGapBridgeOptions& gap_bridge, const HammerOptions& hammer);

  // Takes the newest frame's world and relevance; returns HAMMER's view of
  // the frame lag_frames older (frame -1 while the lag fills).
  HammerFrame Push(const WorldState& world, const RelevanceFrame& relevance);
  // Ends the stream: the lagged frames go through and HAMMER's open
  // episodes are closed. Later calls do nothing.
  void Finish();
  // HAMMER's frames of the states Finish flushed (oldest first; empty
  // before Finish), so the tail of the confidence series is not lost.
  const std::vector<HammerFrame>& flushed_frames() const { return flushed_; }

  const std::vector<RecognizedAction>& actions() const { return hammer_.actions(); }
  // HAMMER's impulses (bumps) so far.
  const std::vector<ImpulseEvent>& impulses() const { return hammer_.impulses(); }
  // The highest TRV each block reached in the relevance pushed so far.
  const std::map<int, double>& peak_trv() const { return peak_trv_; }
  // What HAMMER was fed of each block, frame by frame (after the bridge):
  // what the questions about perception, relevance and the sequence read.
  const QuestionEvidence& evidence() const { return evidence_; }
  // CPU seconds the last Push spent in the stale-gap bridge and in HAMMER.
  double last_bridge_cpu_s() const { return last_bridge_cpu_s_; }
  double last_hammer_cpu_s() const { return last_hammer_cpu_s_; }

 private:
  StaleGapBridge gap_bridge_;
  std::deque<RelevanceFrame> lagged_relevance_;  // in step with gap_bridge_
  // Per block, in how many of lagged_relevance_'s frames it is relevant:
  // what HAMMER, deciding the oldest frame, already knows of the blocks'
  // relevance ahead of it (HammerOptions::gate_models).
  std::map<int, int> relevant_ahead_counts_;
  std::map<int, double> peak_trv_;
  QuestionEvidence evidence_;
  // HAMMER on the oldest lagged frame, then that frame leaves the window.
  HammerFrame UpdateOldest(const WorldState& lagged);
  Hammer hammer_;
  std::vector<HammerFrame> flushed_;
  bool finished_ = false;
  double last_bridge_cpu_s_ = 0;
  double last_hammer_cpu_s_ = 0;
};

}  // namespace heed
