#pragma once

#include <map>
#include <vector>

namespace heed {

// A block became registered (always relevant) because the demonstrator shook
// it (paper, section III-C). The teacher can undo it later.
struct RegistrationEvent {
  int block = -1;
  int frame = 0;  // frame where the shake was recognised
  double t_s = 0;
};

// What the relevance stage says about one frame.
struct RelevanceFrame {
  int frame = 0;
  double t_s = 0;
  std::map<int, double> trv;  // eq. (1), per block id
  // Per block perception listed this frame: the I_m / S term eq. (1) added
  // this frame (the cameras' combined mean saliency over the block, 0 when
  // attributed to something else), before alpha. With it, TRV can be
  // recomputed for other alpha, gamma and threshold without the saliency
  // maps: TRV_t = max(0, TRV_{t-1} + alpha * stimulus - gamma), and a block
  // not listed decays by gamma. Empty in traces written before it.
  std::map<int, double> stimulus;
  std::vector<int> relevant;                         // sorted ids: TRV over threshold, or registered
  std::vector<int> registered;                       // sorted ids registered so far
  std::vector<RegistrationEvent> new_registrations;  // happened this frame
  // Blocks inside a shake episode this frame: their motion is a
  // registration gesture, not an action, so recognition ignores it.
  std::vector<int> shaking;
  // For each block in `shaking`: the frame where its shake episode's first
  // swing began (the episode is recognised a few swings later). Reported
  // for display and traces; recognition does not need it, since it drops
  // the whole manipulation a recognised shake belongs to.
  std::map<int, int> shake_start_frame;
  // Blocks whose shake was recognised this frame (the gesture is complete),
  // whether or not registration is in use: recognition drops the motions
  // of the manipulation the shake belonged to. A block in `shaking` that
  // never appears here was not shaken after all (a few quick reversals of
  // a jittery track), and its motions stand.
  std::vector<int> shakes_recognised;
};

}  // namespace heed
