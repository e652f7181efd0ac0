#include "engine/task/task_action.h"

#include <cctype>
#include <set>

#include "engine/hammer/primitive.h"

namespace heed {

std::string TaskAction::ToString() const { return FormatAction(name, args); }

Status ValidateAction(const TaskAction& action) {
  Primitive primitive;
  if (!PrimitiveFromName(action.name, &primitive)) {
    return Status::Error("unknown action \"" + action.name +
                         "\" (expected moveUp, moveDown, moveLeft, moveRight, placeLeftOf or "
                         "placeRightOf)");
  }
  const int arity = PrimitiveArity(primitive);
  if (static_cast<int>(action.args.size()) != arity) {
    return Status::Error(action.name + " takes " + std::to_string(arity) + " block id" +
                         (arity == 1 ? "" : "s") + ", got " + std::to_string(action.args.size()));
  }
  for (int id : action.args) {
    if (id < 0) return Status::Error("block id " + std::to_string(id) + " is negative");
  }
  if (arity == 2 && action.args[0] == action.args[1]) {
    return Status::Error(action.name + " needs two different blocks, got " + std::to_string(action.args[0]) +
                         " twice");
  }
  return Status::Ok();
}

Status ParseAction(const std::string& text, TaskAction* action) {
  size_t i = 0;
  auto skip_space = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  skip_space();
  TaskAction parsed;
  while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) parsed.name += text[i++];
  skip_space();
  if (parsed.name.empty() || i >= text.size() || text[i] != '(') {
    return Status::Error("\"" + text + "\" is not an action like moveUp(1) or placeRightOf(1,4)");
  }
  ++i;
  while (true) {
    skip_space();
    size_t start = i;
    if (i < text.size() && text[i] == '-') ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    if (i == start || (i == start + 1 && text[start] == '-')) {
      return Status::Error("\"" + text + "\": expected a block id at character " + std::to_string(start + 1));
    }
    if (i - start > 9) {
      return Status::Error("\"" + text + "\": block id at character " + std::to_string(start + 1) +
                           " is too long");
    }
    parsed.args.push_back(std::stoi(text.substr(start, i - start)));
    skip_space();
    if (i < text.size() && text[i] == ',') {
      ++i;
      continue;
    }
    if (i < text.size() && text[i] == ')') {
      ++i;
      break;
    }
    return Status::Error("\"" + text + "\": expected ',' or ')' at character " + std::to_string(i + 1));
  }
  skip_space();
  if (i != text.size()) {
    return Status::Error("\"" + text + "\": unexpected text after the action");
  }
  Status valid = ValidateAction(parsed);
  if (!valid.ok()) return valid;
  *action = parsed;
  return Status::Ok();
}

}  // namespace heed
