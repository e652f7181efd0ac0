#pragma once

// Pieces the generated development sets share (engine/eval/devset.cc, the
// paper's two tasks; engine/eval/novel_devset.cc, random tasks): the
// personas, a seeded draw, desks and their mirror image, cameras, the
// scenario document around a desk, and the distractions. Internal to
// engine/eval.

#include <array>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/sim/scenario.h"

namespace heed::devset {

// A demonstrator persona: the mean of each spec key; every repetition draws
// its own values around these (people are not identical twice).
struct Persona {
  const char* name;
  double speed, pause, hesitation, path_noise, overshoot, linger, align, shake_hz, shake_amp;
};

// The five personas, in generation order.
const std::vector<Persona>& Personas();

// A seeded source of every random choice a generator makes.
class Draw {
 public:
  explicit Draw(unsigned long long seed) : rng_(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double Around(double value, double rel) { return value * Uniform(1 - rel, 1 + rel); }
  bool Chance(double p) { return Uniform(0, 1) < p; }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

std::string HexColor(double r, double g, double b);

// Rounds to a multiple of step, dividing by the whole reciprocal so the JSON
// shows 3.3 rather than 3.3000000000000003.
double Round(double v, double step = 1e-4);

// The layout of one desk before mirroring: block id -> centre on the table,
// the obstacles, and the script, written in the unmirrored frame.
struct Desk {
  std::vector<std::pair<int, std::array<double, 2>>> blocks;
  nlohmann::json obstacles = nlohmann::json::array();
  nlohmann::json script = nlohmann::json::array();
  std::vector<std::string> actions;
  std::vector<int> registered;
};

// Mirrors a desk left-right: x -> -x, and every left in the task becomes a
// right (scenario.md's action names are in the world frame).
void Mirror(Desk* desk);

// Untouched blocks, in front of the row (the forearm passes over them) or
// behind it, clear of every block already on the desk; ids from 5 on.
void AddExtraBlocks(Draw& d, double size, int count, Desk* desk);

// One camera above the teacher's edge on `side` (-1 left, +1 right), with
// images of width x height (640x480 in the paper's sets; a larger image keeps
// 640x480's vertical field of view).
nlohmann::json Camera(Draw& d, const char* name, double side, int width, int height);

// The persona's keys, each drawn around its mean.
nlohmann::json DemonstratorDoc(Draw& d, const Persona& p);

// The heed-scenario/1 document around a desk: table markers, tagged blocks
// of edge about `size`, cameras with images of the given size, imaging,
// the demonstrator, the script and the expected task.
nlohmann::json DressDesk(Draw& d, const Desk& desk, const Persona& persona, const std::string& name,
                         long long seed, double size, int image_width, int image_height);

// Parses a generated document; a generator bug, not bad input, if it fails.
Scenario ParseOrThrow(const nlohmann::json& doc);

// Whether, after every release and at the end, no two blocks touch: the
// task's places keep their gap, nothing was pushed into anything.
bool BlocksApartWhenTheHandIsEmpty(const Scenario& sc);

// The same desk with two or three distractions (plan by `rep`): bumps of
// untouched and of task blocks between steps and a bystander's arm; names
// gain "-distract". Throws std::runtime_error if none can be placed.
nlohmann::json Distracted(nlohmann::json doc, int rep, long long seed);

}  // namespace heed::devset
