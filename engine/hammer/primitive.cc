#include "engine/hammer/primitive.h"

#include <tuple>

namespace heed {

const char* PrimitiveName(Primitive primitive) {
  switch (primitive) {
    case Primitive::kMoveUp:
      return "moveUp";
    case Primitive::kMoveDown:
      return "moveDown";
    case Primitive::kMoveLeft:
      return "moveLeft";
    case Primitive::kMoveRight:
      return "moveRight";
    case Primitive::kPlaceLeftOf:
      return "placeLeftOf";
    case Primitive::kPlaceRightOf:
      return "placeRightOf";
  }
  return "unknown";
}

bool PrimitiveFromName(const std::string& name, Primitive* primitive) {
  static const Primitive kAll[] = {Primitive::kMoveUp,    Primitive::kMoveDown,    Primitive::kMoveLeft,
                                   Primitive::kMoveRight, Primitive::kPlaceLeftOf, Primitive::kPlaceRightOf};
  for (Primitive p : kAll) {
    if (name == PrimitiveName(p)) {
      *primitive = p;
      return true;
    }
  }
  return false;
}

bool IsPlace(Primitive primitive) {
  return primitive == Primitive::kPlaceLeftOf || primitive == Primitive::kPlaceRightOf;
}

int PrimitiveArity(Primitive primitive) { return IsPlace(primitive) ? 2 : 1; }

std::vector<int> ModelKey::Args() const {
  if (IsPlace(primitive)) return {actor, reference};
  return {actor};
}

std::string ModelKey::ToString() const { return FormatAction(PrimitiveName(primitive), Args()); }

bool ModelKey::operator<(const ModelKey& other) const {
  return std::make_tuple(actor, static_cast<int>(primitive), reference) <
         std::make_tuple(other.actor, static_cast<int>(other.primitive), other.reference);
}

bool ModelKey::operator==(const ModelKey& other) const {
  return primitive == other.primitive && actor == other.actor && reference == other.reference;
}

std::string FormatAction(const std::string& name, const std::vector<int>& args) {
  std::string text = name + "(";
  for (size_t i = 0; i < args.size(); ++i) {
    if (i > 0) text += ",";
    text += std::to_string(args[i]);
  }
  return text + ")";
}

}  // namespace heed
