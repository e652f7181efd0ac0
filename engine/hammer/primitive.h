#pragma once

#include <string>
#include <vector>

namespace heed {

// The six primitive actions of the paper (section III-B.1). Directions use
// the world frame of the scenario spec: moveUp = +z, moveDown = -z,
// moveLeft = -x, moveRight = +x; placeRightOf(a, b) = a comes to rest
// proximate to the +x side of b, placeLeftOf(a, b) the -x side.
enum class Primitive {
  kMoveUp,
  kMoveDown,
  kMoveLeft,
  kMoveRight,
  kPlaceLeftOf,
  kPlaceRightOf,
};

// "moveUp", ..., "placeRightOf": the names used in task scripts and in the
// scenario files' `expected` lists.
const char* PrimitiveName(Primitive primitive);

// Parses a primitive's name; returns false for an unknown name.
bool PrimitiveFromName(const std::string& name, Primitive* primitive);

// True for placeLeftOf / placeRightOf (two block arguments).
bool IsPlace(Primitive primitive);

// Number of block arguments the primitive takes (1 for moves, 2 for places).
int PrimitiveArity(Primitive primitive);

// One inverse model: a primitive bound to its blocks. For moves `actor` is
// the moved block and `reference` is -1; for places `actor` is the block
// being placed (a) and `reference` the block it is placed beside (b). The
// actor is the block whose motion the forward model predicts.
struct ModelKey {
  Primitive primitive = Primitive::kMoveUp;
  int actor = -1;
  int reference = -1;

  std::vector<int> Args() const;
  // "moveUp(1)", "placeRightOf(1,4)".
  std::string ToString() const;
  bool operator<(const ModelKey& other) const;
  bool operator==(const ModelKey& other) const;
};

// Formats an action as the scenario files and task scripts write it:
// name(arg1,arg2) with no spaces.
std::string FormatAction(const std::string& name, const std::vector<int>& args);

}  // namespace heed
