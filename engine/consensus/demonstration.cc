#include "engine/consensus/demonstration.h"

namespace heed {

std::set<int> Demonstration::Blocks() const {
  std::set<int> blocks;
  for (const DemonstrationStep& s : steps) blocks.insert(s.action.args.begin(), s.action.args.end());
  for (const TaskRegistration& r : registrations) blocks.insert(r.block);
  return blocks;
}

std::vector<TaskAction> Demonstration::Actions() const {
  std::vector<TaskAction> actions;
  actions.reserve(steps.size());
  for (const DemonstrationStep& s : steps) actions.push_back(s.action);
  return actions;
}

}  // namespace heed
