#include "engine/robot/simon_world.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "engine/scenario_bridge/task_desk_from_scenario.h"
#include "engine/sim/demonstrator.h"
#include "engine/task/task_export.h"

namespace heed {

namespace {

std::string Metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

bool IsPlace(const TaskAction& a) { return a.name == "placeLeftOf" || a.name == "placeRightOf"; }

}  // namespace

bool SimonWorldOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!(lift_height_m > 0)) return fail("lift_height_m must be > 0, got " + std::to_string(lift_height_m));
  if (!(carry_step_m > 0)) return fail("carry_step_m must be > 0, got " + std::to_string(carry_step_m));
  if (!(overlap_tolerance_m >= 0)) {
    return fail("overlap_tolerance_m must be >= 0, got " + std::to_string(overlap_tolerance_m));
  }
  return true;
}

SimonWorld::SimonWorld(const TaskDesk& desk, SimonWorldOptions options) : desk_(desk), options_(options) {
  std::string error;
  if (!options_.Check(&error)) throw std::invalid_argument("SimonWorldOptions: " + error);
  for (const DeskBlock& b : desk.blocks) {
    if (!b.has_position) {
      throw std::invalid_argument("Simon's desk: block " + std::to_string(b.id) + " has no position");
    }
    blocks_.push_back({b.id, b.size_m, b.x_m, b.y_m, b.size_m / 2});
  }
}

const SimonBlock* SimonWorld::FindBlock(int id) const {
  for (const SimonBlock& b : blocks_) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

SimonBlock* SimonWorld::Find(int id) {
  return const_cast<SimonBlock*>(static_cast<const SimonWorld*>(this)->FindBlock(id));
}

const SimonBlock* SimonWorld::Occupant(int self, double x_m, double y_m, double size_m) const {
  for (const SimonBlock& o : blocks_) {
    if (o.id == self) continue;
    const double reach = (size_m + o.size_m) / 2 - options_.overlap_tolerance_m;
    if (std::abs(o.x_m - x_m) < reach && std::abs(o.y_m - y_m) < reach) return &o;
  }
  return nullptr;
}

Status SimonWorld::OnTable(const SimonBlock& b, double x_m, double y_m) const {
  const double half = b.size_m / 2;
  if (std::abs(x_m) + half > desk_.table_width_m / 2 + 1e-9 ||
      std::abs(y_m) + half > desk_.table_depth_m / 2 + 1e-9) {
    return Status::Error("block " + std::to_string(b.id) + " would be off the table at (" + Metres(x_m) +
                         ", " + Metres(y_m) + ") m; the table is " + Metres(desk_.table_width_m) + " x " +
                         Metres(desk_.table_depth_m) + " m");
  }
  return Status::Ok();
}

Status SimonWorld::Spot(const TaskAction& place, double* x_m, double* y_m) const {
  const SimonBlock* a = FindBlock(place.args[0]);
  const SimonBlock* r = FindBlock(place.args[1]);
  const double offset = a->size_m / 2 + r->size_m / 2 + desk_.gap_m;
  *x_m = r->x_m + (place.name == "placeRightOf" ? offset : -offset);
  *y_m = r->y_m;
  return Status::Ok();
}

Status SimonWorld::Step(const std::vector<TaskAction>& steps, size_t index) {
  if (index >= steps.size()) return Status::Error("no step " + std::to_string(index + 1));
  const TaskAction& action = steps[index];
  if (Status v = ValidateAction(action); !v.ok()) return v;
  for (int id : action.args) {
    if (!FindBlock(id)) {
      std::string ids;
      for (const SimonBlock& b : blocks_) ids += (ids.empty() ? "" : ", ") + std::to_string(b.id);
      return Status::Error("unknown block " + std::to_string(id) + " (the desk has blocks " + ids + ")");
    }
  }
  const int b_id = action.args[0];
  SimonBlock* b = Find(b_id);
  const std::string b_name = "block " + std::to_string(b_id);

  if (action.name == "moveUp") {
    if (held_ == b_id && raised_) return Status::Error(b_name + " is already in the air");
    if (held_ != -1 && held_ != b_id) {
      if (raised_) {
        return Status::Error("the hand holds block " + std::to_string(held_) +
                             " in the air; it cannot grasp " + b_name);
      }
      held_ = -1;  // let go of the block it set down
    }
    held_ = b_id;
    raised_ = true;
    b->z_m = b->size_m / 2 + options_.lift_height_m;
    return Status::Ok();
  }

  if (held_ != b_id) {
    return Status::Error(b_name + " is not held" +
                         (held_ == -1 ? std::string(" (the hand is empty)")
                                      : " (the hand holds block " + std::to_string(held_) + ")"));
  }

  if (action.name == "moveLeft" || action.name == "moveRight") {
    if (!raised_)
      return Status::Error(b_name + " is on the table; it must be raised (moveUp) before a carry");
    const double sign = action.name == "moveRight" ? 1.0 : -1.0;
    double x = b->x_m + sign * options_.carry_step_m;
    double y = b->y_m;
    // A carry that a place of the same block ends goes to the place's spot:
    // the relation, not a distance, is what the task recorded.
    for (size_t j = index + 1; j < steps.size(); ++j) {
      const TaskAction& next = steps[j];
      if (next.name == "moveUp" || (IsPlace(next) && next.args[0] != b_id)) break;
      if (IsPlace(next) && FindBlock(next.args[1])) {
        Spot(next, &x, &y);
        const double dx = x - b->x_m;
        if (sign * dx < 0) {
          return Status::Error(action.ToString() + " carries " + b_name + " away from where " +
                               next.ToString() + " (step " + std::to_string(j + 1) +
                               ") puts it: the spot is at x = " + Metres(x) +
                               " m, the block at x = " + Metres(b->x_m) + " m");
        }
        break;
      }
    }
    if (Status s = OnTable(*b, x, y); !s.ok()) return s;
    b->x_m = x;
    b->y_m = y;
    return Status::Ok();
  }

  if (action.name == "moveDown") {
    if (!raised_) return Status::Error(b_name + " is already on the table");
    if (const SimonBlock* o = Occupant(b_id, b->x_m, b->y_m, b->size_m)) {
      return Status::Error("the spot under " + b_name + " at (" + Metres(b->x_m) + ", " + Metres(b->y_m) +
                           ") m is occupied by block " + std::to_string(o->id));
    }
    b->z_m = b->size_m / 2;
    raised_ = false;
    return Status::Ok();
  }

  // placeLeftOf / placeRightOf
  double x = 0, y = 0;
  Spot(action, &x, &y);
  const std::string side = action.name == "placeRightOf" ? "right of" : "left of";
  if (Status s = OnTable(*b, x, y); !s.ok()) {
    return Status::Error("the spot " + side + " block " + std::to_string(action.args[1]) +
                         " is off the table: " + s.message());
  }
  if (const SimonBlock* o = Occupant(b_id, x, y, b->size_m)) {
    return Status::Error("the spot " + side + " block " + std::to_string(action.args[1]) + " at (" +
                         Metres(x) + ", " + Metres(y) + ") m is occupied by block " + std::to_string(o->id));
  }
  b->x_m = x;
  b->y_m = y;
  b->z_m = b->size_m / 2;
  held_ = -1;
  raised_ = false;
  return Status::Ok();
}

Status SimonWorld::Finish() {
  if (held_ != -1 && raised_) {
    return Status::Error("block " + std::to_string(held_) + " is still in the air at the end of the task");
  }
  held_ = -1;
  return Status::Ok();
}

TaskDesk SimonWorld::Desk() const {
  TaskDesk desk = desk_;
  for (DeskBlock& d : desk.blocks) {
    if (const SimonBlock* b = FindBlock(d.id)) {
      d.x_m = b->x_m;
      d.y_m = b->y_m;
    }
  }
  return desk;
}

Status CheckSimonDesk(const TaskDesk& desk, const SimonWorldOptions& options) {
  if (!(std::isfinite(desk.table_width_m) && desk.table_width_m > 0 && std::isfinite(desk.table_depth_m) &&
        desk.table_depth_m > 0)) {
    return Status::Error("the table must have a finite positive width and depth, got " +
                         Metres(desk.table_width_m) + " x " + Metres(desk.table_depth_m) + " m");
  }
  for (size_t i = 0; i < desk.blocks.size(); ++i) {
    const DeskBlock& b = desk.blocks[i];
    const std::string name = "block " + std::to_string(b.id);
    if (!b.has_position) return Status::Error(name + " has no position");
    if (!(std::isfinite(b.size_m) && b.size_m > 0))
      return Status::Error(name + " has no finite positive size");
    if (!std::isfinite(b.x_m) || !std::isfinite(b.y_m))
      return Status::Error(name + " has a position that is not finite");
    const double half = b.size_m / 2;
    if (std::abs(b.x_m) + half > desk.table_width_m / 2 + 1e-9 ||
        std::abs(b.y_m) + half > desk.table_depth_m / 2 + 1e-9) {
      return Status::Error(name + " at (" + Metres(b.x_m) + ", " + Metres(b.y_m) +
                           ") m stands off the table (" + Metres(desk.table_width_m) + " x " +
                           Metres(desk.table_depth_m) + " m)");
    }
    for (size_t j = 0; j < i; ++j) {
      const DeskBlock& o = desk.blocks[j];
      if (o.id == b.id) return Status::Error("block " + std::to_string(b.id) + " is on the desk twice");
      const double reach = (b.size_m + o.size_m) / 2 - options.overlap_tolerance_m;
      if (std::abs(o.x_m - b.x_m) < reach && std::abs(o.y_m - b.y_m) < reach) {
        return Status::Error(name + " at (" + Metres(b.x_m) + ", " + Metres(b.y_m) + ") m overlaps block " +
                             std::to_string(o.id) + " at (" + Metres(o.x_m) + ", " + Metres(o.y_m) +
                             ") m: two blocks cannot stand in one place");
      }
    }
  }
  return Status::Ok();
}

DryRunResult DryRun(const SimonWorld& world, const std::vector<TaskAction>& steps) {
  SimonWorld copy = world;
  DryRunResult result;
  for (size_t i = 0; i < steps.size(); ++i) {
    Status s = copy.Step(steps, i);
    if (!s.ok()) {
      result.status = s;
      result.failed_step = static_cast<int>(i) + 1;
      return result;
    }
  }
  if (Status s = copy.Finish(); !s.ok()) {
    result.status = s;
    result.failed_step = static_cast<int>(steps.size());
  }
  return result;
}

TaskDesk SimonDeskFromScenario(const Scenario& scenario, bool final_layout) {
  TaskDesk desk = TaskDeskFromScenario(scenario);
  if (!final_layout) return desk;
  const Demonstrator demonstrator(scenario);
  const DeskState end = demonstrator.StateAt(demonstrator.duration_s());
  for (const BlockState& b : end.blocks) {
    if (DeskBlock* d = desk.FindBlock(b.id)) {
      d->x_m = b.center_in_world.x();
      d->y_m = b.center_in_world.y();
    }
  }
  return desk;
}

}  // namespace heed
