#include "engine/io/calibration.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>

#include "engine/core/nesting_depth.h"

namespace heed {

namespace {

// Larger than any camera's image side; refuses nonsense before it is cast.
constexpr int kMaxImageSidePx = 100000;
// Rows or columns of a calibration matrix (3x3, or 1x4 to 1x14).
constexpr int kMaxMatrixSide = 16;

Status ReadInt(const cv::FileStorage& fs, const std::string& path, const char* key, int* value) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return Status::Error(path + ": missing field '" + key + "'");
  if (!node.isInt() && !node.isReal()) {
    return Status::Error(path + ": field '" + key + "' must be a number");
  }
  // Range first: converting a double outside int's range (1e30, inf, NaN)
  // is undefined behaviour (UBSan: float-cast-overflow).
  const double real = node.real();
  if (!(real > 0)) return Status::Error(path + ": field '" + key + "' must be positive");
  if (real > kMaxImageSidePx || real != std::floor(real)) {
    return Status::Error(path + ": field '" + key + "' must be a whole pixel count up to " +
                         std::to_string(kMaxImageSidePx));
  }
  *value = static_cast<int>(real);
  return Status::Ok();
}

Status ReadMat(const cv::FileStorage& fs, const std::string& path, const char* key, cv::Mat* m) {
  const cv::FileNode node = fs[key];
  if (node.empty()) return Status::Error(path + ": missing field '" + key + "'");
  // OpenCV allocates rows x cols from the header before it reads the data:
  // a header of 3 x 2^30 asked for 48 GB (found by tests/fuzz/calibration_fuzzer).
  // A calibration matrix is at most 3x3 or 1x14, so the sides are bounded.
  if (!node.isMap() || !node["rows"].isInt() || !node["cols"].isInt() || node["rows"].real() < 1 ||
      node["rows"].real() > kMaxMatrixSide || node["cols"].real() < 1 ||
      node["cols"].real() > kMaxMatrixSide) {
    return Status::Error(path + ": field '" + key + "' is not an OpenCV matrix (!!opencv-matrix) of 1 to " +
                         std::to_string(kMaxMatrixSide) + " rows and columns");
  }
  try {
    node >> *m;
  } catch (const cv::Exception&) {
    return Status::Error(path + ": field '" + key + "' is not an OpenCV matrix (!!opencv-matrix)");
  }
  if (m->empty()) {
    return Status::Error(path + ": field '" + key + "' is not an OpenCV matrix (!!opencv-matrix)");
  }
  if (m->channels() != 1) {
    return Status::Error(path + ": field '" + key + "' must be a one-channel matrix, has " +
                         std::to_string(m->channels()) + " channels");
  }
  m->convertTo(*m, CV_64F);
  return Status::Ok();
}

// The line of byte `pos`, for messages.
int LineOf(const std::string& text, size_t pos) {
  int line = 1;
  for (size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

bool StartsWith(const std::string& text, size_t pos, const char* prefix) {
  return text.compare(pos, std::strlen(prefix), prefix) == 0;
}

// Debian's OpenCV 4.6 XML parser dereferences null when the file ends inside
// a tag (its skipSpaces() returns null at the end of the stream and parseTag()
// does not check it after an attribute's '='; found by
// tests/fuzz/calibration_fuzzer: the 14 bytes `<?xml version=` SEGV, and so
// does every calibration file cut off after `type_id=`). A signal cannot be
// caught, so an XML file is handed to OpenCV only when it is structurally
// complete, which keeps OpenCV's parser from ever reaching the end of the
// stream inside a construct:
//   - the declaration `<?xml ... ?>` is closed;
//   - every comment is closed by `-->`, every tag by `>` outside quotes, and
//     every quoted attribute value by its quote;
//   - no other `<!...>` or `<?...?>` constructs (OpenCV writes none, and
//     refuses them anyway: "Directive tags are not allowed here");
//   - one root element, <opencv_storage>, whose elements are balanced and
//     which is closed; after it only white space and comments.
// Everything else (attribute syntax, values, empty tags) is left to OpenCV,
// which refuses what it does not read with an exception.
// Files that do not start with `<?xml` (after an optional UTF-8 BOM) are not
// XML to OpenCV (it tells the format by those bytes) and pass unchecked.
// Returns the reason a file is not complete, or "" when it is; *deepest is
// the deepest element nesting seen.
std::string IncompleteXmlReason(const std::string& text, size_t* deepest) {
  *deepest = 0;
  size_t pos = StartsWith(text, 0, "\xEF\xBB\xBF") ? 3 : 0;
  if (!StartsWith(text, pos, "<?xml")) return "";
  const size_t n = text.size();
  auto at = [&](size_t p) { return " (line " + std::to_string(LineOf(text, p)) + ")"; };
  // The declaration: up to "?>" outside quotes.
  {
    size_t q = pos + 5;
    while (q < n && !StartsWith(text, q, "?>")) {
      if (text[q] == '"' || text[q] == '\'') {
        const size_t close = text.find(text[q], q + 1);
        if (close == std::string::npos) return "the declaration's quoted value is not closed" + at(q);
        q = close;
      }
      ++q;
    }
    if (q >= n) return "the declaration <?xml ... ?> is not closed" + at(pos);
    pos = q + 2;
  }
  std::vector<std::pair<std::string, size_t>> open;  // element names and where they start
  bool root_seen = false;
  bool root_closed = false;
  while (pos < n) {
    const char c = text[pos];
    if (c != '<') {
      if (open.empty() && c != ' ' && c != '\t' && c != '\r' && c != '\n') {
        return std::string(root_closed ? "text after </opencv_storage>" : "text before <opencv_storage>") +
               at(pos);
      }
      ++pos;
      continue;
    }
    if (StartsWith(text, pos, "<!--")) {
      const size_t close = text.find("-->", pos + 4);
      if (close == std::string::npos) return "a comment is not closed by -->" + at(pos);
      pos = close + 3;
      continue;
    }
    if (StartsWith(text, pos, "<!"))
      return "a <!...> directive, which OpenCV's XML files do not have" + at(pos);
    if (StartsWith(text, pos, "<?")) return "a second <?...?> declaration" + at(pos);
    const bool closing = pos + 1 < n && text[pos + 1] == '/';
    size_t q = pos + 1 + (closing ? 1 : 0);
    const size_t name_begin = q;
    while (q < n && (std::isalnum(static_cast<unsigned char>(text[q])) || text[q] == '_' || text[q] == '-'))
      ++q;
    const std::string name = text.substr(name_begin, q - name_begin);
    if (name.empty()) return "a tag without a name" + at(pos);
    // The tag's end: '>' outside quotes; a '<' first means it never closed.
    while (q < n && text[q] != '>') {
      if (text[q] == '"' || text[q] == '\'') {
        const size_t close = text.find(text[q], q + 1);
        if (close == std::string::npos) return "an attribute value of <" + name + "> is not closed" + at(q);
        q = close;
      } else if (text[q] == '<') {
        return "the tag <" + name + "> is not closed by '>'" + at(pos);
      }
      ++q;
    }
    if (q >= n)
      return "the file ends inside the tag <" + std::string(closing ? "/" : "") + name + ">" + at(pos);
    const bool empty_element = !closing && text[q - 1] == '/';
    if (closing) {
      if (open.empty() || open.back().first != name) {
        return "</" + name + "> closes " +
               (open.empty() ? std::string("nothing") : "<" + open.back().first + ">") + at(pos);
      }
      open.pop_back();
      root_closed = open.empty();
    } else {
      if (root_closed) return "a second root element <" + name + "> after </opencv_storage>" + at(pos);
      if (open.empty() && name != "opencv_storage")
        return "the root element is <" + name + ">, not <opencv_storage>" + at(pos);
      root_seen = true;
      if (empty_element) {
        root_closed = root_closed || open.empty();
      } else {
        open.emplace_back(name, pos);
        *deepest = std::max(*deepest, open.size());
      }
    }
    pos = q + 1;
  }
  if (!open.empty()) {
    return "the file ends inside <" + open.back().first + ">, opened" + at(open.back().second) +
           ", which is not closed";
  }
  if (!root_seen) return "no <opencv_storage> root element";
  return "";
}

// Debian's OpenCV 4.6 YAML (and JSON) reader recurses once per level of
// nesting, in parseValue and convertToCollection: a file nested 50,000
// levels overflows the stack (SIGSEGV). A calibration file nests three
// levels (the top map, a matrix, its data), so the depth is bounded before
// OpenCV sees the text. The count never falls below what OpenCV's parser
// reaches, whatever it makes of quotes and comments:
//   - block levels: a line is one level deeper than the line enclosing it
//     (the last one indented less), plus what it opens itself: OpenCV
//     hands a line's innermost collection the lines indented past it, so
//     the levels a line opens count for every line inside it;
//   - on one line, every '-' but a number's sign and every ':' (compact
//     sequences, "- - x" and "---x", and maps OpenCV nests on one line:
//     its block parser ends a plain scalar at its first ':', whatever
//     follows, and makes it a key, so "a: b: c: 1" and "a s:x s:x 1" nest
//     a map per colon);
//   - flow levels: every '[' and '{' opens one, even inside what looks like
//     a quoted scalar or a comment (OpenCV reads a key up to its ':' with
//     quotes in it, so `{"key: [[[...` nests: found by
//     tests/fuzz/calibration_yaml_fuzzer); a ']' or '}' closes one only
//     outside anything that may be a quoted scalar (from any quote to its
//     closing quote, across lines) or a comment, so text can never lower
//     the count below the real depth.
// A file of more than max_depth collections (not nested) inside a quoted
// scalar or comment is refused too; a calibration file has about six.
// Returns why the text nests too deep, or "" when it does not.
std::string YamlNestingProblem(const std::string& text, int max_depth) {
  // The lines enclosing the current one, innermost last: each one's
  // indentation and the depth reached at its end.
  struct Enclosing {
    size_t indent;
    int depth;
  };
  std::vector<Enclosing> enclosing;
  int block_depth = 0;  // the depth reached at the end of the last line with content
  int flow = 0;
  char quote = 0;  // the quote of a scalar that may be open (across lines)
  size_t i = 0;
  int line = 0;
  const size_t n = text.size();
  const size_t first = text.find_first_not_of(" \t\r\n");
  const bool json = first != std::string::npos && text[first] == '{';
  auto too_deep = [&]() {
    return "nested deeper than " + std::to_string(max_depth) + " levels (line " + std::to_string(line) + ")";
  };
  while (i < n) {
    ++line;
    const size_t end = std::min(text.find('\n', i), n);
    size_t p = i;
    // Every line, whatever may be open: inside a flow or a quote the
    // indentation and dashes may mean nothing to OpenCV, but counting them
    // can only over-count, and skipping them could let block nesting past.
    // (JSON, which OpenCV tells by its first '{', has no block levels.)
    if (!json) {
      while (p < end && text[p] == ' ') ++p;
      // YAML forbids tabs in indentation, and how deep a tab indents is
      // the parser's guess: refused rather than guessed.
      if (p < end && text[p] == '\t') {
        size_t q = p;
        while (q < end && (text[q] == ' ' || text[q] == '\t' || text[q] == '\r')) ++q;
        if (q < end && text[q] != '#') return "a tab in the indentation (line " + std::to_string(line) + ")";
      }
      const size_t indent = p - i;
      const bool content = p < end && text[p] != '#' && text[p] != '\r';
      if (content) {
        while (!enclosing.empty() && enclosing.back().indent >= indent) enclosing.pop_back();
        int depth = (enclosing.empty() ? 0 : enclosing.back().depth) + 1;
        // On one line OpenCV opens a level for every '-' of a sequence
        // ("- - - x", and "a: ---...1" without spaces) and every ':' of a
        // plain scalar ("a: b: c: 1", "a:b:c:1", "a s:x s:x 1" nest maps,
        // though YAML forbids it); all found by
        // tests/fuzz/calibration_yaml_fuzzer. Counted anywhere on the line,
        // quoted or not (at worst an over-count: a calibration file has at
        // most a few on a line, a time in a quoted date); a '-' before a
        // digit or '.' is a number's sign, so a matrix's data does not count.
        for (size_t q = p; q < end; ++q) {
          if (text[q] == ':') ++depth;
          if (text[q] == '-' && !(q + 1 < end && (std::isdigit(static_cast<unsigned char>(text[q + 1])) ||
                                                  text[q + 1] == '.'))) {
            ++depth;
          }
        }
        if (depth + flow > max_depth) return too_deep();
        enclosing.push_back({indent, depth});
        block_depth = depth;
      }
    }
    bool comment = false;
    for (; p < end; ++p) {
      const char c = text[p];
      if (c == '[' || c == '{') {
        if (block_depth + ++flow > max_depth) return too_deep();
        continue;
      }
      if (comment) continue;
      if (quote != 0) {
        if (c == '\\' && quote == '"' && p + 1 < end && text[p + 1] == '"') {
          ++p;  // an escaped quote (never a bracket: those all count)
        } else if (c == quote) {
          quote = 0;
        }
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#' && (p == i || text[p - 1] == ' ' || text[p - 1] == '\t')) {
        comment = true;
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      }
    }
    i = end + 1;
  }
  return "";
}

// Debian's OpenCV 4.6 YAML reader never returns on text after its first
// document: after the top-level collection (a flow one, or a block one that
// a "..." line ends) it steps three bytes on, expecting "---" or "...", and
// on a '-' that starts neither it loops without moving ("[]:ab-", "a: 1" then
// "...-"; found by tests/fuzz/calibration_yaml_fuzzer). A calibration file
// is one document whose top level is a block map of fields, so a top level
// in flow style and any text after a "..." line are refused before OpenCV
// sees them. A block top level also ends where a line is indented less than
// the collection (" a: 1" then "x y-z"; "!-", "  a: 1" then "x\t(-": the
// same loop, found by the same fuzzer), so the top level must be a map whose
// first field name starts at the first column of its own line: then no line
// can be indented less. OpenCV writes calibrations that way, as do ROS's
// camera_info files. Returns why, or "" when the document is such a map.
std::string YamlDocumentProblem(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] == '{') return "";  // empty, or JSON
  bool started = false;                                             // the top level's first line seen
  int ended_at = 0;                                                 // the line of a "..." document end
  size_t i = 0;
  int line = 0;
  const size_t n = text.size();
  auto blank_from = [&](size_t p, size_t end) {
    while (p < end && (text[p] == ' ' || text[p] == '\t' || text[p] == '\r')) ++p;
    return p == end || text[p] == '#';
  };
  while (i < n) {
    ++line;
    const size_t end = std::min(text.find('\n', i), n);
    const size_t from = i;
    i = end + 1;
    if (blank_from(from, end)) continue;
    if (ended_at != 0) {
      return "text after the end of the document ('...' on line " + std::to_string(ended_at) + ") on line " +
             std::to_string(line) + "; a calibration file is one document";
    }
    if (!started && text[from] == '%') continue;  // a directive
    if (text.compare(from, 3, "...") == 0) {
      ended_at = line;
      if (!blank_from(from + 3, end)) {
        return "text after the end of the document ('...' on line " + std::to_string(line) +
               "); a calibration file is one document";
      }
      continue;
    }
    if (started) continue;
    if (text.compare(from, 3, "---") == 0) {
      if (blank_from(from + 3, end)) continue;
      return "not a calibration file: text on the '---' line (line " + std::to_string(line) +
             "); a calibration file's fields start on the lines after it";
    }
    const char c = text[from];
    if (static_cast<unsigned char>(c) <= ' ') {
      return "not a calibration file: the top level starts indented (line " + std::to_string(line) +
             "); a calibration file's field names start at the first column";
    }
    if (c == '[' || c == '{') {
      return "not a calibration file: the top level is in flow style (line " + std::to_string(line) +
             "); a calibration file's top level is a map of fields, one per line";
    }
    // YAML's indicators: a sequence, a tag, an anchor, an alias, a complex
    // key, a block scalar, reserved characters. None starts a field name.
    if (std::strchr("-!&*?|>@`", c) != nullptr) {
      return std::string("not a calibration file: line ") + std::to_string(line) + " starts with '" + c +
             "', not a field name; a calibration file's top level is a map of fields, one per line";
    }
    started = true;
  }
  return "";
}

}  // namespace

CalibrationLoadResult LoadCalibrationFile(const std::string& path) {
  CalibrationLoadResult result;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    result.status = Status::Error(path + ": calibration file not found");
    return result;
  }
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      result.status = Status::Error(path + ": cannot read the calibration file: " + std::strerror(errno));
      return result;
    }
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) {
      result.status = Status::Error(path + ": cannot read the calibration file: " + std::strerror(errno));
      return result;
    }
  }
  // gzip's magic bytes: OpenCV decompresses a file whose name ends in .gz;
  // Heed checks and parses the text itself (below), so it says what to do.
  if (StartsWith(text, 0, "\x1f\x8b")) {
    result.status =
        Status::Error(path +
                      ": a gzip-compressed file; decompress it first (calibration files are read as "
                      "OpenCV YAML/XML/JSON text)");
    return result;
  }
  // YAML, XML and JSON are text: a NUL byte is never valid, and Debian's
  // OpenCV 4.6 XML parser dereferences null on one in the prolog (SEGV,
  // found by tests/fuzz/calibration_fuzzer), so such files stop here.
  if (const size_t nul = text.find('\0'); nul != std::string::npos) {
    result.status = Status::Error(path + ": not a text file (a NUL byte at offset " + std::to_string(nul) +
                                  "); expected OpenCV YAML/XML/JSON");
    return result;
  }
  size_t xml_depth = 0;
  if (const std::string why = IncompleteXmlReason(text, &xml_depth); !why.empty()) {
    result.status = Status::Error(path + ": not a complete OpenCV XML file: " + why);
    return result;
  }
  // OpenCV's parsers recurse per level (above); a calibration file nests
  // three levels, so anything deeper than kMaxJsonNestingDepth is refused
  // before it can overflow the stack.
  if (xml_depth > static_cast<size_t>(kMaxJsonNestingDepth)) {
    result.status =
        Status::Error(path + ": XML elements nested deeper than " + std::to_string(kMaxJsonNestingDepth) +
                      " levels; a calibration file nests three");
    return result;
  }
  if (xml_depth == 0) {
    if (const std::string why = YamlNestingProblem(text, kMaxJsonNestingDepth); !why.empty()) {
      result.status = Status::Error(path + ": " + why + "; a calibration file nests three");
      return result;
    }
    if (const std::string why = YamlDocumentProblem(text); !why.empty()) {
      result.status = Status::Error(path + ": " + why);
      return result;
    }
  }
  cv::FileStorage fs;
  try {
    // OpenCV parses the bytes checked above (MEMORY), not the file again:
    // given a path it would decompress a name ending in .gz (past the checks
    // on the text), cut the path at its last '?' (OpenCV's "file?params"),
    // and read whatever the file holds by then.
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    result.status =
        Status::Error(path + ": not a readable OpenCV YAML/XML/JSON file (" + std::string(e.err) + ")");
    return result;
  } catch (const std::exception& e) {
    // OpenCV's parsers also throw standard exceptions on some malformed
    // files (std::length_error; found by tests/fuzz/calibration_fuzzer).
    result.status = Status::Error(path + ": not a readable OpenCV YAML/XML/JSON file (" + e.what() + ")");
    return result;
  }
  if (!fs.isOpened()) {
    result.status = Status::Error(path + ": not a readable OpenCV YAML/XML/JSON file");
    return result;
  }
  // fs[key] asserts (throws cv::Exception) when the top level is a sequence
  // or a scalar (found by tests/fuzz/calibration_fuzzer).
  if (!fs.root().isMap()) {
    result.status = Status::Error(path + ": not a calibration file (the top level is not a map of fields)");
    return result;
  }
  CameraIntrinsics in;
  cv::Mat k, d;
  Status s = ReadInt(fs, path, "image_width", &in.width_px);
  if (s.ok()) s = ReadInt(fs, path, "image_height", &in.height_px);
  if (s.ok()) s = ReadMat(fs, path, "camera_matrix", &k);
  if (s.ok() && (k.rows != 3 || k.cols != 3)) {
    s = Status::Error(path + ": field 'camera_matrix' must be 3x3, is " + std::to_string(k.rows) + "x" +
                      std::to_string(k.cols));
  }
  if (s.ok()) s = ReadMat(fs, path, "distortion_coefficients", &d);
  if (!s.ok()) {
    result.status = s;
    return result;
  }
  in.fx = k.at<double>(0, 0);
  in.fy = k.at<double>(1, 1);
  in.cx = k.at<double>(0, 2);
  in.cy = k.at<double>(1, 2);
  // isfinite(fx): YAML's .Inf reads as a number and would pass "> 0".
  if (!(in.fx > 0) || !(in.fy > 0) || !std::isfinite(in.fx) || !std::isfinite(in.fy) ||
      !std::isfinite(in.cx) || !std::isfinite(in.cy)) {
    result.status = Status::Error(path + ": field 'camera_matrix' needs positive fx, fy and finite cx, cy");
    return result;
  }
  const int n = static_cast<int>(d.total());
  if (n < 4) {
    result.status =
        Status::Error(path + ": field 'distortion_coefficients' needs at least 4 values (k1 k2 p1 p2), has " +
                      std::to_string(n));
    return result;
  }
  const cv::Mat flat = d.reshape(1, 1);
  for (int i = 0; i < n; ++i) {
    const double v = flat.at<double>(0, i);
    if (!std::isfinite(v)) {
      result.status = Status::Error(path + ": field 'distortion_coefficients' has a non-finite value");
      return result;
    }
    if (i < 5) {
      in.distortion[i] = v;
    } else if (v != 0.0) {
      result.status =
          Status::Error(path +
                        ": field 'distortion_coefficients' uses terms beyond k3 (rational/thin-prism "
                        "model), which Heed's camera model does not support");
      return result;
    }
  }
  result.intrinsics = in;
  result.status = Status::Ok();
  return result;
}

}  // namespace heed
