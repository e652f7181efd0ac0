#include "engine/io/calibration.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace heed {
namespace {

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(Calibration, ReadsTheFileOpenCvsCalibrationToolsWrite) {
  const CalibrationLoadResult r =
      LoadCalibrationFile(std::string(HEED_TEST_DATA_DIR) + "/perception/left_calibration.yaml");
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.intrinsics.width_px, 640);
  EXPECT_EQ(r.intrinsics.height_px, 480);
  EXPECT_DOUBLE_EQ(r.intrinsics.fx, 482.5);
  EXPECT_DOUBLE_EQ(r.intrinsics.fy, 481.9);
  EXPECT_DOUBLE_EQ(r.intrinsics.cy, 241.7);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[0], -0.031);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[3], -0.0002);
}

TEST(Calibration, RoundTripsAFileWrittenWithFileStorage) {
  const std::string path = Temp("cam.yaml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 1280 << "image_height" << 720;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 900, 0, 640, 0, 901, 360, 0, 0, 1);
    fs << "distortion_coefficients" << (cv::Mat_<double>(1, 4) << 0.1, -0.2, 0.0, 0.0);
  }
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.intrinsics.width_px, 1280);
  EXPECT_DOUBLE_EQ(r.intrinsics.fy, 901);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[1], -0.2);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[4], 0.0);
}

TEST(Calibration, UnreadableFileIsAClearError) {
  const std::string path = Temp("garbage.yaml");
  std::ofstream(path) << "this: is: not [ yaml {";
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find(path), std::string::npos) << r.status.message();
  const CalibrationLoadResult missing = LoadCalibrationFile(Temp("no-such-file.yaml"));
  ASSERT_FALSE(missing.status.ok());
  EXPECT_NE(missing.status.message().find("not found"), std::string::npos);
}

TEST(Calibration, MissingOrMalformedFieldsAreNamed) {
  const std::string path = Temp("partial.yaml");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << (cv::Mat_<double>(3, 3) << 480, 0, 320, 0, 480, 240, 0, 0, 1);
  }
  CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("distortion_coefficients"), std::string::npos) << r.status.message();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << (cv::Mat_<double>(2, 2) << 480, 0, 0, 480);
    fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  }
  r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("3x3"), std::string::npos) << r.status.message();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_height" << 480;
  }
  r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("image_width"), std::string::npos) << r.status.message();
}

// Inputs found while writing tests/fuzz/calibration_fuzzer (docs/fuzzing.md): each must
// be refused with a message naming the field, not cast or accepted.
// The file is removed when the test ends.
struct TempYaml {
  TempYaml(const std::string& name, const std::string& text) : path(Temp(name)) {
    std::ofstream(path) << text;
  }
  ~TempYaml() { std::remove(path.c_str()); }
  operator const std::string&() const { return path; }
  std::string path;
};

const char kMatrices[] =
    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
    "   data: [ 480., 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
    "   data: [ 0., 0., 0., 0., 0. ]\n";

// Found by tests/fuzz/calibration_fuzzer: a file whose top level is not a map
// made OpenCV's FileStorage::operator[] throw out of the reader.
TEST(Calibration, AFileWhoseTopLevelIsNotAMapIsRefused) {
  for (const char* text : {"%YAML:1.0\n---\n- 640\n- 480\n", "%YAML:1.0\n---\n640\n", "[640, 480]\n"}) {
    const TempYaml path("notmap.yaml", text);
    CalibrationLoadResult r;
    ASSERT_NO_THROW(r = LoadCalibrationFile(path)) << text;
    ASSERT_FALSE(r.status.ok()) << text;
    EXPECT_NE(r.status.message().find(path.path + ": not a"), std::string::npos) << r.status.message();
  }
}

// Found by tests/fuzz/calibration_fuzzer: OpenCV allocates a matrix's
// rows x cols from its header before reading the data, so a header claiming
// 3 x 2^30 doubles asked for 24 GB and ran out of memory.
TEST(Calibration, AMatrixHeaderClaimingHugeSizeIsRefusedBeforeAllocating) {
  const TempYaml path("hugemat.yaml",
                      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 1073741824\n   dt: d\n"
                      "   data: [ 480., 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
                      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                      "   data: [ 0., 0., 0., 0., 0. ]\n");
  CalibrationLoadResult r;
  ASSERT_NO_THROW(r = LoadCalibrationFile(path));
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(
      r.status.message().find("'camera_matrix' is not an OpenCV matrix (!!opencv-matrix) of 1 to 16 rows"),
      std::string::npos)
      << r.status.message();
}

// The fuzzer's crash inputs, kept in its corpus: each is refused with a
// message naming the file; none throws (before the fixes: std::length_error
// out of OpenCV's YAML parser, cv::Exception out of FileStorage::operator[],
// an allocation of tens of GB, a SEGV in OpenCV's XML parser on NUL bytes
// and another on the 14 bytes `<?xml version=`).
TEST(Calibration, TheFuzzersCrashInputsAreRefused) {
  const std::string dir = std::string(HEED_SOURCE_DIR) + "/tests/fuzz/corpus/calibration/";
  for (const char* name :
       {"crash-length-error.yaml", "crash-top-level-not-a-map.yaml", "crash-huge-matrix-header.xml",
        "crash-nul-in-xml-prolog.xml", "crash-xml-truncated-prolog.xml"}) {
    // The reader tells the format by content; copy without the extension
    // the way the fuzzer wrote it.
    std::ifstream in(dir + name, std::ios::binary);
    ASSERT_TRUE(in) << dir + name;
    std::ostringstream text;
    text << in.rdbuf();
    const TempYaml path("fuzzcrash", text.str());
    CalibrationLoadResult r;
    ASSERT_NO_THROW(r = LoadCalibrationFile(path)) << name;
    ASSERT_FALSE(r.status.ok()) << name;
    EXPECT_EQ(r.status.message().rfind(path.path + ": ", 0), 0u) << name << ": " << r.status.message();
  }
}

TEST(Calibration, AnImageSizeBeyondAnIntIsRefusedNotCast) {
  const TempYaml path("huge.yaml",
                      std::string("%YAML:1.0\n---\nimage_width: 1.0e+30\nimage_height: 480\n") + kMatrices);
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("'image_width' must be a whole pixel count"), std::string::npos)
      << r.status.message();
  const TempYaml frac("frac.yaml",
                      std::string("%YAML:1.0\n---\nimage_width: 640\nimage_height: 479.5\n") + kMatrices);
  const CalibrationLoadResult f = LoadCalibrationFile(frac);
  ASSERT_FALSE(f.status.ok());
  EXPECT_NE(f.status.message().find("'image_height' must be a whole pixel count"), std::string::npos)
      << f.status.message();
}

TEST(Calibration, AnInfiniteFocalLengthIsRefused) {
  const TempYaml path("inf.yaml",
                      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                      "   data: [ .Inf, 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
                      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                      "   data: [ 0., 0., 0., 0., 0. ]\n");
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok()) << "accepted fx = " << r.intrinsics.fx;
  EXPECT_NE(r.status.message().find("camera_matrix"), std::string::npos) << r.status.message();
}

TEST(Calibration, AThreeChannelCameraMatrixIsRefused) {
  const TempYaml path(
      "channels.yaml",
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: \"3d\"\n"
      "   data: [ 480., 0., 320., 0., 480., 240., 0., 0., 1., 480., 0., 320., 0., 480., 240., 0., 0., 1.,\n"
      "           480., 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
      "   data: [ 0., 0., 0., 0., 0. ]\n");
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok()) << "accepted fx " << r.intrinsics.fx << " cx " << r.intrinsics.cx;
  EXPECT_NE(r.status.message().find("'camera_matrix' must be a one-channel matrix"), std::string::npos)
      << r.status.message();
}

// An XML calibration as OpenCV writes it, with a comment and the type_id
// attributes whose '=' the 4.6 parser trips over when the file ends there.
std::string XmlCalibration() {
  return "<?xml version=\"1.0\"?>\n<opencv_storage>\n<!-- left camera -->\n"
         "<image_width>640</image_width>\n<image_height>480</image_height>\n"
         "<camera_matrix type_id=\"opencv-matrix\">\n  <rows>3</rows>\n  <cols>3</cols>\n  <dt>d</dt>\n"
         "  <data>\n    480. 0. 320. 0. 481. 240. 0. 0. 1.</data></camera_matrix>\n"
         "<distortion_coefficients type_id=\"opencv-matrix\">\n  <rows>1</rows>\n  <cols>5</cols>\n  "
         "<dt>d</dt>\n"
         "  <data>\n    0.1 -0.2 0. 0. 0.</data></distortion_coefficients>\n"
         "</opencv_storage>\n";
}

// Debian's OpenCV 4.6 XML parser dereferences null when the file ends inside
// a tag (a SEGV, which no catch can stop: before the fix this test crashed at
// the cut after the first `type_id=`). Every cut of a complete file is
// refused with the file's name; the whole file still reads.
TEST(Calibration, AnXmlFileCutOffAnywhereIsRefusedNotParsed) {
  const std::string full = XmlCalibration();
  const size_t root_end = full.find("</opencv_storage>") + std::string("</opencv_storage>").size();
  for (size_t cut = 1; cut < root_end; ++cut) {
    const TempYaml path("cut.xml", full.substr(0, cut));
    CalibrationLoadResult r;
    ASSERT_NO_THROW(r = LoadCalibrationFile(path)) << cut;
    ASSERT_FALSE(r.status.ok()) << "cut at " << cut << ": " << full.substr(0, cut);
    EXPECT_EQ(r.status.message().rfind(path.path + ": ", 0), 0u) << r.status.message();
  }
  const TempYaml whole("whole.xml", full);
  const CalibrationLoadResult r = LoadCalibrationFile(whole);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_DOUBLE_EQ(r.intrinsics.fy, 481);
  EXPECT_DOUBLE_EQ(r.intrinsics.distortion[1], -0.2);
}

// What the XML check refuses is said with the line it is on.
TEST(Calibration, AnIncompleteXmlFileSaysWhatIsMissingAndWhere) {
  auto refusal = [](const std::string& text) {
    const TempYaml path("incomplete.xml", text);
    const CalibrationLoadResult r = LoadCalibrationFile(path);
    EXPECT_FALSE(r.status.ok()) << text;
    return r.status.message();
  };
  EXPECT_NE(refusal("<?xml version=")
                .find("not a complete OpenCV XML file: the declaration <?xml ... ?> is not closed"),
            std::string::npos);
  const std::string head = "<?xml version=\"1.0\"?>\n<opencv_storage>\n";
  EXPECT_NE(
      refusal(head + "<camera_matrix type_id=").find("the file ends inside the tag <camera_matrix> (line 3)"),
      std::string::npos);
  EXPECT_NE(refusal(head + "<image_width>640</image_width>\n")
                .find("the file ends inside <opencv_storage>, opened (line 2), which is not closed"),
            std::string::npos);
  EXPECT_NE(
      refusal(head + "<!-- a comment\n</opencv_storage>\n").find("a comment is not closed by --> (line 3)"),
      std::string::npos);
  EXPECT_NE(refusal(head + "<a>1</b>\n</opencv_storage>\n").find("</b> closes <a> (line 3)"),
            std::string::npos);
  EXPECT_NE(refusal("<?xml version=\"1.0\"?>\n<calibration></calibration>\n")
                .find("the root element is <calibration>, not <opencv_storage>"),
            std::string::npos);
  EXPECT_NE(refusal(head + "<!DOCTYPE x>\n</opencv_storage>\n").find("a <!...> directive"),
            std::string::npos);
}

// OpenCV is handed the bytes that were checked, not the path: given a path
// it cuts it at the last '?' (its "file?params" syntax) and decompresses a
// name ending in .gz, past every check made on the file's text. Before the
// fix the first file was refused as unreadable (OpenCV opened "cam") and the
// second, a gzip of the 14 bytes `<?xml version=`, crashed the program.
TEST(Calibration, OpenCvParsesTheCheckedBytesNotThePathAgain) {
  const TempYaml question("cam?left.xml", XmlCalibration());
  const CalibrationLoadResult r = LoadCalibrationFile(question);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_DOUBLE_EQ(r.intrinsics.fx, 480);

  const unsigned char gz[] = {0x1f, 0x8b, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0x03, 0xb3, 0xb1,
                              0xaf, 0xc8, 0xcd, 0x51, 0x28, 0x4b, 0x2d, 0x2a, 0xce, 0xcc, 0xcf, 0xb3,
                              0x05, 0x00, 0x00, 0x2d, 0x27, 0x6d, 0x0e, 0x00, 0x00, 0x00};
  const TempYaml packed("prolog.xml.gz", std::string(reinterpret_cast<const char*>(gz), sizeof(gz)));
  CalibrationLoadResult z;
  ASSERT_NO_THROW(z = LoadCalibrationFile(packed));
  ASSERT_FALSE(z.status.ok());
  EXPECT_NE(z.status.message().find(packed.path + ": a gzip-compressed file; decompress it first"),
            std::string::npos)
      << z.status.message();
}

// OpenCV's YAML/JSON/XML readers recurse once per level of nesting: 50,000
// levels overflowed the stack (SIGSEGV) before the depth was bounded.
std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = Temp(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The file at `path` is refused with a message that says `says`.
void ExpectRefused(const std::string& path, const std::string& says) {
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok()) << path;
  EXPECT_NE(r.status.message().find(says), std::string::npos) << r.status.message();
}

void ExpectTooDeep(const std::string& path) {
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find(path), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("nested deeper than 64"), std::string::npos) << r.status.message();
}

TEST(Calibration, AYamlFileNestedFiftyThousandFlowLevelsIsRefusedNotParsed) {
  const int n = 50000;
  ExpectTooDeep(WriteText(
      "deep-flow.yaml", "%YAML:1.0\n---\nimage_width: " + std::string(n, '[') + std::string(n, ']') + "\n"));
  ExpectTooDeep(WriteText(
      "deep-map.yaml", "%YAML:1.0\n---\na: " + [&] {
        std::string t;
        for (int i = 0; i < n; ++i) t += "{b: ";
        return t + "1" + std::string(n, '}') + "\n";
      }()));
}

TEST(Calibration, AYamlFileNestedByCompactSequencesOrIndentationIsRefused) {
  std::string dashes = "%YAML:1.0\n---\na:\n  ";
  for (int i = 0; i < 50000; ++i) dashes += "- ";
  ExpectTooDeep(WriteText("deep-dashes.yaml", dashes + "1\n"));
  std::string indented = "%YAML:1.0\n---\n";
  for (int i = 0; i < 100; ++i) indented += std::string(i, ' ') + "k" + std::to_string(i) + ":\n";
  ExpectTooDeep(WriteText("deep-indent.yaml", indented + std::string(100, ' ') + "v: 1\n"));
}

TEST(Calibration, JsonAndXmlNestedFiftyThousandLevelsAreRefused) {
  const int n = 50000;
  ExpectTooDeep(
      WriteText("deep.json", "{\"image_width\": " + std::string(n, '[') + std::string(n, ']') + "}"));
  std::string xml = "<?xml version=\"1.0\"?>\n<opencv_storage>";
  for (int i = 0; i < n; ++i) xml += "<a>";
  for (int i = 0; i < n; ++i) xml += "</a>";
  ExpectTooDeep(WriteText("deep.xml", xml + "</opencv_storage>\n"));
}

TEST(Calibration, AQuoteOrCommentCannotHideNestingFromTheCount) {
  // Found by tests/fuzz/calibration_yaml_fuzzer: OpenCV reads a key up to
  // its ':' with a quote in it, so `{"image_width*: [[[...` nests 49,920
  // levels; a count that skipped quoted text missed them (stack overflow).
  ExpectTooDeep(
      WriteText("quoted-key.yaml", "%YAML:1.0\n---\n{\"image_width*: " + std::string(49920, '[') + "1]}\n"));
  // Closing brackets in a quoted scalar or a comment do not close a level.
  std::string lowered = "%YAML:1.0\n---\na: ";
  for (int i = 0; i < 200; ++i) lowered += "[ \"]\", ";
  ExpectTooDeep(WriteText("quoted-closers.yaml", lowered + "1\n"));
  // Keys on one line: OpenCV nests "a :sb: sb: sb: ..." a map per key
  // (found by the fuzzer: 49,920 keys overflowed the stack).
  std::string keys = "%YAML:1.0\n---\na :";
  for (int i = 0; i < 49920; ++i) keys += "sb: ";
  ExpectTooDeep(WriteText("keys.yaml", keys + "1\n"));
  // Dashes without spaces: OpenCV nests "a: ---...1" a sequence per '-'.
  ExpectTooDeep(WriteText("dashes.yaml", "%YAML:1.0\n---\na: " + std::string(49920, '-') + "1\n"));
  // Tabs in indentation (forbidden in YAML; their depth is a guess).
  ExpectRefused(WriteText("tabs.yaml", "%YAML:1.0\n---\na:\n\tb: 1\n"), "a tab in the indentation (line 4)");
}

TEST(Calibration, EveryColonOfAPlainKeyIsALevel) {
  // OpenCV's block parser ends a plain scalar at its first ':', whatever
  // follows, and makes it a map's key: "a s:x s:x ..." nests a map per
  // colon. Found by tests/fuzz/calibration_yaml_fuzzer ("a s:" then "\xa0/b:s:"
  // 49,920 times: stack overflow); a count of ": " alone missed them.
  std::string fuzzed = "%YAML:1.0\n---\na s:";
  for (int i = 0; i < 49920; ++i) fuzzed += "\xa0/b:s:";
  ExpectTooDeep(WriteText("colon-nbsp.yaml", fuzzed + "0\n"));
  std::string tight = "%YAML:1.0\n---\na ";
  for (int i = 0; i < 49920; ++i) tight += "s:x ";
  ExpectTooDeep(WriteText("colon-no-space.yaml", tight + "1\n"));
}

TEST(Calibration, LevelsOpenedOnALineCountForTheLinesInsideIt) {
  // Thirty lines of thirty keys "k:k:...k:", each line indented past the
  // innermost key of the line above (so its map holds the next line): 30 x
  // 30 levels. A count that took each line's own keys plus the number of
  // indentation levels saw at most 60.
  std::string stacked = "%YAML:1.0\n---\n";
  size_t column = 0;
  for (int line = 0; line < 30; ++line) {
    stacked += std::string(column, ' ');
    for (int k = 0; k < 30; ++k) stacked += "k:";
    stacked += "\n";
    column += 2 * 30;
  }
  ExpectTooDeep(WriteText("stacked-keys.yaml", stacked + std::string(column, ' ') + "v: 1\n"));
}

TEST(Calibration, TextAfterTheFirstDocumentIsRefusedNotParsed) {
  // OpenCV 4.6's YAML reader loops for good on a '-' three bytes after its
  // first document's end (found by tests/fuzz/calibration_yaml_fuzzer as a
  // timeout; before the check this test never returned).
  const std::string flow = WriteText("flow-top.yaml", "%YAML:1.0\n---\n[]:ab-\n");
  ExpectRefused(flow, flow + ": not a calibration file: the top level is in flow style (line 3)");
  ExpectRefused(WriteText("after-end.yaml", "%YAML:1.0\n---\na: 1\n...-\n"),
                "text after the end of the document ('...' on line 4)");
  ExpectRefused(WriteText("after-end-2.yaml", "%YAML:1.0\n---\na: 1\n...\n# note\n b-\n"),
                "on line 6; a calibration file is one document");
}

TEST(Calibration, ATopLevelThatIsNotAMapAtTheFirstColumnIsRefusedNotParsed) {
  // A top-level collection that starts indented, or after a tag, ends at a
  // line indented less than it; OpenCV 4.6's YAML reader then loops for good
  // on a '-' in that line, as after a "..." (found by
  // tests/fuzz/calibration_yaml_fuzzer as two timeouts, minimised to the
  // first and fifth files; before the check this test never returned).
  struct Case {
    const char* body;
    const char* why;
  };
  for (const Case& k : {Case{" -&\nx x-\n \n", "the top level starts indented (line 3)"},
                        Case{" a: b\nx y-z\n\n", "the top level starts indented (line 3)"},
                        Case{"# note\n - b\nx --\n", "the top level starts indented (line 4)"},
                        Case{"  a: 1\n# note\n b-\n", "the top level starts indented (line 3)"},
                        Case{"!- -x\nx (-\nJ", "line 3 starts with '!', not a field name"},
                        Case{"!-\n  a: 1\nx\t(-\nJ", "line 3 starts with '!', not a field name"},
                        Case{"- a\n", "line 3 starts with '-', not a field name"},
                        Case{"--- a: 1\n", "text on the '---' line (line 3)"}}) {
    SCOPED_TRACE(k.body);
    const std::string path = WriteText("top-level.yaml", std::string("%YAML:1.0\n---\n") + k.body);
    ExpectRefused(path, path + ": not a calibration file: " + k.why);
  }
}

TEST(Calibration, ACalibrationWithQuotesCommentsAndBracketsInThemStillLoads) {
  const std::string path = WriteText("quoted.yaml",
                                     "%YAML:1.0\n---\n# it's [the] left camera [[\n"
                                     "calibration_time: \"2024-05-02 [10:14]\"\nnote: 'a ] b'\n"
                                     "image_width: 640\nimage_height: 480\n"
                                     "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                                     "   data: [ 480., 0., 320., 0., 480., 240., 0., 0., 1. ]\n"
                                     "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 4\n"
                                     "   dt: d\n   data: [ 0., 0., 0., 0. ]\n");
  const CalibrationLoadResult r = LoadCalibrationFile(path);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(r.intrinsics.width_px, 640);
}

}  // namespace
}  // namespace heed
