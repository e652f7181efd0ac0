#pragma once

#include <cstddef>
#include <string>

namespace heed {

// The deepest nesting of arrays and objects any of Heed's JSON files has
// (a scenario: root, "blocks", a block, "tags" is four levels; a session
// trace reaches seven) is far below this; a hostile file of a million "["
// is far above. JSON parsers and the code walking their result recurse per
// level (nlohmann's dump(), OpenCV's FileStorage), so a deep file would
// overflow the stack before any field could be checked: every reader
// refuses one before parsing it (docs/desk-layout.md, "Limits").
constexpr int kMaxJsonNestingDepth = 64;

// Why `text` nests JSON arrays/objects deeper than `max_depth`, as
// "nested deeper than 64 levels at line L, column C", or "" when it does
// not. Counts '[' and '{' outside strings (with their escapes), so it
// gives the same depth a parser would on a valid file, and a bound (never
// an under-count) on an invalid one. Linear in the text, no allocation.
inline std::string JsonNestingProblem(const std::string& text, int max_depth = kMaxJsonNestingDepth) {
  int depth = 0;
  bool in_string = false;
  size_t line = 1, line_start = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    }
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        return "nested deeper than " + std::to_string(max_depth) + " levels of arrays and objects at line " +
               std::to_string(line) + ", column " + std::to_string(i - line_start + 1);
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return "";
}

}  // namespace heed
