#include "engine/eval/novel_devset.h"

#include "engine/eval/devset_parts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace heed {
namespace {

using devset::Desk;
using devset::Draw;
using devset::Round;
using nlohmann::json;

// Where blocks may stand and be set down (table frame, metres): inside the
// four table markers with a margin, and inside both cameras' views.
constexpr double kMaxX = 0.32;
constexpr double kMinY = -0.08;
constexpr double kMaxY = 0.14;
// A lateral move shorter than this is not a clear moveLeft/moveRight; the
// carries and slides go at least this far along x, and no farther across
// (y) than along.
constexpr double kMinLateralM = 0.08;

struct Spot {
  double x = 0, y = 0;
};

double Apart(const Spot& a, const Spot& b) { return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)); }

bool OnDesk(const Spot& s) { return std::abs(s.x) <= kMaxX && s.y >= kMinY && s.y <= kMaxY; }

// One random task on one desk, written as it is drawn: the script, the
// expected actions (shared/spec/scenario.md: a lift is a moveUp, a carry or
// a slide a moveLeft/moveRight, a lowering a moveDown, and a block that
// comes to rest beside another gets a place action after its last move),
// and the registrations.
class TaskDraw {
 public:
  TaskDraw(Draw& d, double size, double gap) : d_(d), size_(size), gap_(gap) {}

  bool DrawDesk(int blocks) {
    for (int id = 1; id <= blocks; ++id) {
      bool placed = false;
      for (int tries = 0; tries < 400 && !placed; ++tries) {
        const Spot s{d_.Uniform(-kMaxX, kMaxX), d_.Uniform(kMinY, kMaxY)};
        // Room on both sides of every block, for a place beside it.
        if (!FreeOf(s, -1, -1, 2.6 * size_)) continue;
        desk_.blocks.push_back({id, {Round(s.x), Round(s.y)}});
        at_[id] = {Round(s.x), Round(s.y)};
        placed = true;
      }
      if (!placed) return false;
    }
    return true;
  }

  // A block shaken where it stands: registered, and never moved after.
  void Register(int id, double shake_s) {
    desk_.script.push_back({{"grasp", id}});
    desk_.script.push_back({{"shake", Round(shake_s, 0.01)}});
    desk_.script.push_back({{"release", true}});
    registered_.insert(id);
    desk_.registered.push_back(id);
  }

  // One manipulation of a block the task may move; false if none fits.
  bool Manipulate() {
    for (int tries = 0; tries < 200; ++tries) {
      const int b = PickBlock();
      const double kind = d_.Uniform(0, 1);
      if (kind < 0.45   ? CarryBeside(b)
          : kind < 0.65 ? CarryToFreeSpot(b)
          : kind < 0.85 ? SlideBeside(b)
                        : SlideToFreeSpot(b)) {
        return true;
      }
    }
    return false;
  }

  Desk& desk() { return desk_; }
  bool used_registered_reference() const { return used_registered_reference_; }

 private:
  // Every block at least `clearance` from `s` (max-norm of the centres),
  // except the two given.
  bool FreeOf(const Spot& s, int except_a, int except_b, double clearance) const {
    for (const auto& [id, p] : at_) {
      if (id != except_a && id != except_b && Apart(p, s) < clearance) return false;
    }
    return true;
  }

  // Movable blocks: not registered; a third of the time one already moved
  // (a block moved again after it was placed).
  int PickBlock() {
    std::vector<int> movable, moved;
    for (const auto& [id, p] : at_) {
      if (registered_.count(id)) continue;
      movable.push_back(id);
      if (moved_.count(id)) moved.push_back(id);
    }
    const std::vector<int>& from = (!moved.empty() && d_.Chance(0.33)) ? moved : movable;
    return from[static_cast<size_t>(d_.Uniform(0, from.size() - 1e-9))];
  }

  // The reference of a place: a registered block first, while none has been
  // used yet (its registration is what makes it the reference).
  int PickReference(int b) {
    std::vector<int> others;
    for (const auto& [id, p] : at_) {
      if (id == b) continue;
      if (registered_.count(id) && !used_registered_reference_) return id;
      others.push_back(id);
    }
    return others[static_cast<size_t>(d_.Uniform(0, others.size() - 1e-9))];
  }

  // Where b would rest beside c, on the side it comes from (a slide must
  // not pass through c) or on either side (a carry goes over it).
  bool BesideSpot(int b, int c, bool from_own_side, Spot* spot, bool* right_of) const {
    const Spot& pb = at_.at(b);
    const Spot& pc = at_.at(c);
    bool right = pb.x > pc.x;
    if (!from_own_side && std::abs(pb.x - pc.x) < 2 * kMinLateralM) right = !right;
    *right_of = right;
    *spot = {Round(pc.x + (right ? 1 : -1) * (size_ + gap_)), pc.y};
    // No third block proximate to the spot, so the place names one
    // reference only.
    return OnDesk(*spot) && FreeOf(*spot, b, c, 2 * size_ + gap_ + 0.03) && Lateral(pb, *spot);
  }

  bool FreeSpot(int b, Spot* spot) {
    for (int tries = 0; tries < 60; ++tries) {
      const Spot s{Round(d_.Uniform(-kMaxX, kMaxX)), Round(d_.Uniform(kMinY, kMaxY))};
      if (FreeOf(s, b, -1, 2 * size_ + 0.05) && Lateral(at_.at(b), s)) {
        *spot = s;
        return true;
      }
    }
    return false;
  }

  static bool Lateral(const Spot& from, const Spot& to) {
    const double dx = std::abs(to.x - from.x), dy = std::abs(to.y - from.y);
    return dx >= kMinLateralM && dy <= dx;
  }

  // A slide along the table touches nothing on its way: every block but the
  // reference keeps a block's width and 2.5 cm from the path, the reference
  // a block's width and 1 cm (it ends beside it).
  bool PathClear(int b, int reference, const Spot& to) const {
    const Spot& from = at_.at(b);
    for (int k = 1; k <= 40; ++k) {
      const double f = k / 40.0;
      const Spot p{from.x + f * (to.x - from.x), from.y + f * (to.y - from.y)};
      for (const auto& [id, q] : at_) {
        if (id == b) continue;
        const double clearance = size_ + (id == reference ? 0.01 : 0.025);
        if (Apart(p, q) < clearance) return false;
      }
    }
    return true;
  }

  std::string Move(const char* name, int b) const {
    return std::string(name) + "(" + std::to_string(b) + ")";
  }
  std::string Lateral(int b, const Spot& to) const {
    return Move(to.x > at_.at(b).x ? "moveRight" : "moveLeft", b);
  }
  std::string Place(int b, int c, bool right_of) const {
    return std::string(right_of ? "placeRightOf(" : "placeLeftOf(") + std::to_string(b) + "," +
           std::to_string(c) + ")";
  }

  double LiftHeight() { return Round(d_.Uniform(size_ + 0.035, size_ + 0.07), 0.001); }

  // A small adjustment of the block on the table before letting go, a fifth
  // of the time: an adjustment, not an action (Table I's aligning).
  void MaybeNudge() {
    if (!d_.Chance(0.2)) return;
    const double dy = Round((d_.Chance(0.5) ? 1 : -1) * d_.Uniform(0.004, 0.01), 0.001);
    desk_.script.push_back({{"nudge", {0.0, dy}}});
  }

  void Finish(int b, const Spot& to) {
    MaybeNudge();
    desk_.script.push_back({{"release", true}});
    at_[b] = to;
    moved_.insert(b);
  }

  bool CarryBeside(int b) {
    const int c = PickReference(b);
    Spot to;
    bool right_of = false;
    if (!BesideSpot(b, c, false, &to, &right_of)) return false;
    desk_.script.push_back({{"grasp", b}});
    desk_.script.push_back({{"lift", LiftHeight()}});
    desk_.script.push_back({{"carry", {{right_of ? "rightOf" : "leftOf", c}, {"gap", gap_}}}});
    desk_.script.push_back({{"lower", true}});
    desk_.actions.insert(desk_.actions.end(),
                         {Move("moveUp", b), Lateral(b, to), Move("moveDown", b), Place(b, c, right_of)});
    if (registered_.count(c)) used_registered_reference_ = true;
    Finish(b, to);
    return true;
  }

  bool CarryToFreeSpot(int b) {
    Spot to;
    if (!FreeSpot(b, &to)) return false;
    desk_.script.push_back({{"grasp", b}});
    desk_.script.push_back({{"lift", LiftHeight()}});
    desk_.script.push_back({{"carry", {{"to", {to.x, to.y}}}}});
    desk_.script.push_back({{"lower", true}});
    desk_.actions.insert(desk_.actions.end(), {Move("moveUp", b), Lateral(b, to), Move("moveDown", b)});
    Finish(b, to);
    return true;
  }

  bool SlideBeside(int b) {
    const int c = PickReference(b);
    Spot to;
    bool right_of = false;
    if (!BesideSpot(b, c, true, &to, &right_of) || !PathClear(b, c, to)) return false;
    desk_.script.push_back({{"grasp", b}});
    desk_.script.push_back({{"slide", {{right_of ? "rightOf" : "leftOf", c}, {"gap", gap_}}}});
    desk_.actions.insert(desk_.actions.end(), {Lateral(b, to), Place(b, c, right_of)});
    if (registered_.count(c)) used_registered_reference_ = true;
    Finish(b, to);
    return true;
  }

  bool SlideToFreeSpot(int b) {
    Spot to;
    if (!FreeSpot(b, &to) || !PathClear(b, -1, to)) return false;
    desk_.script.push_back({{"grasp", b}});
    desk_.script.push_back({{"slide", {{"to", {to.x, to.y}}}}});
    desk_.actions.push_back(Lateral(b, to));
    Finish(b, to);
    return true;
  }

  Draw& d_;
  const double size_;
  const double gap_;
  Desk desk_;
  std::map<int, Spot> at_;
  std::set<int> registered_;
  std::set<int> moved_;
  bool used_registered_reference_ = false;
};

// One demonstration, or an empty document if this draw did not fit (the
// caller draws again).
json NovelScenario(int index, long long seed, const devset::Persona& persona) {
  Draw d(static_cast<unsigned long long>(seed));
  const bool mirrored = d.Chance(0.5);
  const bool hd = d.Chance(0.25);
  const double size = Round(d.Uniform(0.05, 0.065), 0.001);
  const double gap = Round(d.Uniform(0.015, 0.025), 0.001);
  const int blocks = 4 + static_cast<int>(d.Uniform(0, 3 - 1e-9));
  const int manipulations = 2 + static_cast<int>(d.Uniform(0, 4 - 1e-9));
  TaskDraw task(d, size, gap);
  if (!task.DrawDesk(blocks)) return json();
  if (d.Chance(0.35)) task.Register(1 + static_cast<int>(d.Uniform(0, blocks - 1e-9)), d.Uniform(1.2, 2.0));
  for (int m = 0; m < manipulations; ++m) {
    if (!task.Manipulate()) return json();
  }
  // A registration is only taught where the task uses the block.
  if (!task.desk().registered.empty() && !task.used_registered_reference()) return json();
  Desk& desk = task.desk();
  if (mirrored) devset::Mirror(&desk);
  char number[16];
  std::snprintf(number, sizeof(number), "%02d", index);
  std::string name =
      std::string(index % 2 == 1 ? "noveltune" : "novelcheck") + "-" + number + "-" + persona.name;
  if (mirrored) name += "-m";
  if (hd) name += "-720p";
  json doc = devset::DressDesk(d, desk, persona, name, seed, size, hd ? 1280 : 640, hd ? 720 : 480);
  const Scenario sc = devset::ParseOrThrow(doc);
  if (!devset::BlocksApartWhenTheHandIsEmpty(sc)) return json();
  // Bumps and bystanders on every third demonstration.
  if (index % 3 == 0) {
    try {
      doc = devset::Distracted(std::move(doc), 1 + index % 5, seed);
    } catch (const std::runtime_error&) {
      return json();
    }
  }
  return doc;
}

}  // namespace

bool NovelDevsetOptions::Check(std::string* error) const {
  if (count < 2 || count > 1000) {
    if (error) *error = "count must be from 2 to 1000 (both parts need a demonstration)";
    return false;
  }
  return true;
}

std::vector<DevsetScenario> GenerateNovelDevset(const NovelDevsetOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw std::invalid_argument("NovelDevsetOptions: " + error);
  const auto& personas = devset::Personas();
  std::vector<DevsetScenario> set;
  for (int index = 1; index <= options.count; ++index) {
    const devset::Persona& persona = personas[static_cast<size_t>(index - 1) % personas.size()];
    json doc;
    for (int attempt = 0; attempt < 200 && doc.is_null(); ++attempt) {
      doc = NovelScenario(index, options.seed * 100000 + index * 211 + attempt, persona);
    }
    if (doc.is_null()) {
      throw std::runtime_error("novel devset: no desk fits demonstration " + std::to_string(index));
    }
    set.push_back({doc["name"].get<std::string>() + ".json", std::move(doc)});
  }
  return set;
}

}  // namespace heed
