// A session folder written from hand-made frames (no rendering): lossless
// streams, batches, the edit log and every kind of bad input (issue 13).

#include "engine/session/session.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/session/session_csv.h"
#include "engine/session/session_recording.h"
#include "tests/engine/session/session_test_util.h"
#include "tests/support/temp_dir.h"

namespace heed {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDir;
using testing::MakeFrame;
using testing::WriteTinySession;

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void ExpectFramesBitExact(const std::string& dir, int n) {
  SessionReader reader;
  {
    const Status opened = reader.Open(dir);
    ASSERT_TRUE(opened.ok()) << opened.message();
  }
  ASSERT_EQ(reader.frames().size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    StereoFrame want, got;
    FrameResult r;
    MakeFrame(i, &want, &r);
    const Status s = reader.ReadFrame(i, &got);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(got.index, i);
    EXPECT_EQ(got.t_s, want.t_s);
    for (int c = 0; c < 2; ++c) {
      ASSERT_EQ(got.image[c].size(), want.image[c].size());
      EXPECT_EQ(cv::norm(got.image[c], want.image[c], cv::NORM_INF), 0) << "frame " << i << " camera " << c;
    }
  }
}

TEST(Session, StoresBothStreamsLosslessly) {
  const std::string dir = FreshTempDir("session_lossless");
  ASSERT_TRUE(WriteTinySession(dir, 40).ok());
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  // This build's OpenCV writes FFV1 and reads it back exactly (checked at
  // run time by DetectLosslessStorage); either way the pixels must match.
  std::cout << "storage: " << FrameStorageName(reader.storage()) << "\n";
  EXPECT_TRUE(reader.finished());
  EXPECT_FALSE(reader.recovered());
  ExpectFramesBitExact(dir, 40);
}

TEST(Session, PngFallbackIsLosslessToo) {
  const std::string dir = FreshTempDir("session_png");
  SessionWriterOptions options;
  options.force_png = true;
  ASSERT_TRUE(WriteTinySession(dir, 12, options).ok());
  EXPECT_TRUE(fs::exists(dir + "/left/000011.png"));
  ExpectFramesBitExact(dir, 12);
}

TEST(Session, CommitsInBatchesOfAtMostOneSecond) {
  const std::string dir = FreshTempDir("session_batches");
  SessionWriter writer;
  ASSERT_TRUE(writer.Create(dir, testing::TinyMetadata()).ok());
  for (int i = 0; i < 65; ++i) {
    StereoFrame f;
    FrameResult r;
    MakeFrame(i, &f, &r);
    ASSERT_TRUE(writer.Add(f, r).ok());
    // At 30 fps a batch is 30 frames: frame 30 starts the second batch.
    EXPECT_EQ(writer.frames_committed(), i < 30 ? 0 : (i < 60 ? 30 : 60)) << "after frame " << i;
  }
  // Not finished: a reader sees the committed batches only, as after a crash.
  SessionReader reader;
  {
    const Status opened = reader.Open(dir);
    ASSERT_TRUE(opened.ok()) << opened.message();
  }
  EXPECT_EQ(reader.frames().size(), 60u);
  EXPECT_TRUE(reader.recovered());
  EXPECT_TRUE(Has(reader.message(), "60 frames recovered")) << reader.message();
}

TEST(Session, StoresPerFrameSeries) {
  const std::string dir = FreshTempDir("session_series");
  ASSERT_TRUE(WriteTinySession(dir, 5).ok());
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  SqliteStatement st(reader.db(), "SELECT trv, stimulus FROM relevance WHERE frame = 4 AND block = 1");
  ASSERT_TRUE(st.Step());
  EXPECT_EQ(st.Double(0), 2.0);
  EXPECT_EQ(st.Double(1), 0.25);
  SqliteStatement conf(reader.db(),
                       "SELECT confidence FROM confidence WHERE frame = 3 AND model = 'placeRightOf(1,4)'");
  ASSERT_TRUE(conf.Step());
  EXPECT_EQ(conf.Double(0), 6.0);
  SqliteStatement times(reader.db(), "SELECT t_left_s, t_right_s FROM frames WHERE frame = 2");
  ASSERT_TRUE(times.Step());
  EXPECT_EQ(times.Double(0), 2 / 30.0);
  EXPECT_EQ(times.Double(1), 2 / 30.0 + 0.001);
  EXPECT_EQ(reader.metadata().layout.blocks.at(0).tags.at(0).tag, 10);
}

TEST(Session, ExportsCsvWithTimeFirstAndOneColumnPerSeries) {
  const std::string dir = FreshTempDir("session_csv");
  ASSERT_TRUE(WriteTinySession(dir, 3).ok());
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  std::string csv;
  ASSERT_TRUE(SessionToCsv(reader, &csv).ok());
  std::istringstream in(csv);
  std::string header, row0, row2;
  std::getline(in, header);
  std::getline(in, row0);
  std::getline(in, row2);
  std::getline(in, row2);
  EXPECT_EQ(header.rfind("time,", 0), 0u) << header;
  EXPECT_TRUE(Has(header, ",trv/1")) << header;
  EXPECT_TRUE(Has(header, ",confidence/placeRightOf(1;4)")) << header;
  EXPECT_TRUE(Has(header, ",block/1/x")) << header;
  const auto columns = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  EXPECT_EQ(columns(row2), columns(header));
  EXPECT_EQ(row2.rfind("0.066666666666666666,", 0), 0u) << row2;  // 2/30 s, exact
}

TEST(Session, EditLogIsAppendOnlyWithTimes) {
  const std::string dir = FreshTempDir("session_edits");
  SessionWriter writer;
  ASSERT_TRUE(writer.Create(dir, testing::TinyMetadata()).ok());
  ASSERT_TRUE(writer.AppendEdit("reject", {{"step", 2}}).ok());
  ASSERT_TRUE(writer.AppendEdit("relabel", {{"step", 0}, {"to", "moveLeft(1)"}}).ok());
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  std::vector<SessionEdit> edits;
  ASSERT_TRUE(reader.ReadEdits(&edits).ok());
  ASSERT_EQ(edits.size(), 2u);
  EXPECT_EQ(edits[0].kind, "reject");
  EXPECT_EQ(edits[1].detail, R"j({"step":0,"to":"moveLeft(1)"})j");
  EXPECT_EQ(edits[0].time_utc.size(), 24u) << edits[0].time_utc;  // 2026-12-15T02:30:00.123Z
  // The database itself refuses to rewrite history.
  SqliteDb db;
  ASSERT_TRUE(db.Open(dir + "/session.sqlite", false, false).ok());
  const Status s = db.Exec("UPDATE edits SET kind = 'confirm'");
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(Has(s.message(), "append-only")) << s.message();
  EXPECT_FALSE(db.Exec("DELETE FROM edits").ok());
}

// A session of schema version 1 (before camera gaps: no frames.gap) is
// still read, every frame with both cameras' images.
TEST(Session, ReadsSchemaVersion1) {
  const std::string dir = FreshTempDir("session_v1");
  ASSERT_TRUE(WriteTinySession(dir, 5).ok());
  {
    SqliteDb db;
    ASSERT_TRUE(db.Open(dir + "/session.sqlite", false, false).ok());
    ASSERT_TRUE(db.Exec("ALTER TABLE frames DROP COLUMN gap").ok());
    ASSERT_TRUE(db.Exec("UPDATE meta SET value = '1' WHERE key = 'schema_version'").ok());
  }
  SessionReader reader;
  const Status opened = reader.Open(dir);
  ASSERT_TRUE(opened.ok()) << opened.message();
  EXPECT_EQ(reader.schema_version(), 1);
  ASSERT_EQ(reader.frames().size(), 5u);
  EXPECT_EQ(reader.gap_frames(), 0);
  for (size_t i = 0; i < 5; ++i) {
    StereoFrame stored, made;
    FrameResult unused;
    ASSERT_TRUE(reader.ReadFrame(i, &stored).ok());
    MakeFrame(static_cast<int>(i), &made, &unused);
    for (int c = 0; c < 2; ++c) {
      EXPECT_FALSE(stored.missing[c]);
      EXPECT_EQ(cv::norm(stored.image[c], made.image[c], cv::NORM_INF), 0) << "frame " << i;
    }
  }
  fs::remove_all(dir);
}

// The teaching station appends review edits to a finished session from
// its own connection (a reopened session, or one just recorded).
TEST(Session, EditsAreAppendedToAFinishedSession) {
  const std::string dir = FreshTempDir("session_append");
  ASSERT_TRUE(WriteTinySession(dir, 2).ok());
  EXPECT_TRUE(IsSessionFolder(dir));
  EXPECT_FALSE(IsSessionFolder(dir + "/left"));
  ASSERT_TRUE(AppendSessionEdit(dir, "confirm", {{"kind", "confirm"}, {"step", 1}}).ok());
  ASSERT_TRUE(AppendSessionEdit(dir, "undo", {{"kind", "undo"}}).ok());
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  std::vector<SessionEdit> edits;
  ASSERT_TRUE(reader.ReadEdits(&edits).ok());
  ASSERT_EQ(edits.size(), 2u);
  EXPECT_EQ(edits[0].kind, "confirm");
  EXPECT_EQ(nlohmann::json::parse(edits[0].detail)["step"], 1);
  EXPECT_EQ(edits[1].kind, "undo");
  EXPECT_FALSE(edits[1].time_utc.empty());
  const Status bad = AppendSessionEdit(dir + "/left", "confirm", nlohmann::json::object());
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(Has(bad.message(), dir + "/left: not a session")) << bad.message();
  fs::remove_all(dir);
}

TEST(SessionBadInput, NewerSchemaIsRefusedWithItsVersion) {
  const std::string dir = FreshTempDir("session_newer");
  ASSERT_TRUE(WriteTinySession(dir, 2).ok());
  {
    SqliteDb db;
    ASSERT_TRUE(db.Open(dir + "/session.sqlite", false, false).ok());
    ASSERT_TRUE(db.Exec("UPDATE meta SET value = '99' WHERE key = 'schema_version'").ok());
  }
  SessionReader reader;
  const Status s = reader.Open(dir);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Has(s.message(), dir + "/session.sqlite")) << s.message();
  EXPECT_TRUE(Has(s.message(), "schema version 99 is newer")) << s.message();
}

TEST(SessionBadInput, ASchemaVersionWithTrailingLettersIsRefused) {
  // Before: std::stoi read "2abc" as 2 and the session opened.
  const std::string dir = FreshTempDir("schema-letters");
  ASSERT_TRUE(WriteTinySession(dir, 2).ok());
  {
    SqliteDb db;
    ASSERT_TRUE(db.Open(dir + "/session.sqlite", false, false).ok());
    ASSERT_TRUE(db.Exec("UPDATE meta SET value = '2abc' WHERE key = 'schema_version'").ok());
  }
  SessionReader reader;
  const Status s = reader.Open(dir);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Has(s.message(), "schema_version '2abc' is not a number")) << s.message();
}

// The page number of table `name`'s root and the database's page size.
void RootPage(const std::string& db_path, const std::string& name, int64_t* page, int64_t* page_size) {
  SqliteDb db;
  ASSERT_TRUE(db.Open(db_path, false, true).ok());
  SqliteStatement root(db, "SELECT rootpage FROM sqlite_master WHERE name = '" + name + "'");
  ASSERT_TRUE(root.Step());
  *page = root.Int(0);
  SqliteStatement size(db, "PRAGMA page_size");
  ASSERT_TRUE(size.Step());
  *page_size = size.Int(0);
}

TEST(SessionBadInput, RandomBytesOnATablesPageAreDamageNotAnIdenticalReplay) {
  // Before: 4 KiB of random bytes on the blocks table's page went unseen
  // (replay compares the frames' traces, not that table): "0 differ; task
  // identical", while SQLite's integrity check failed.
  const std::string dir = FreshTempDir("damaged-page");
  ASSERT_TRUE(WriteTinySession(dir, 40).ok());
  const std::string db_path = dir + "/session.sqlite";
  int64_t page = 0, page_size = 0;
  RootPage(db_path, "blocks", &page, &page_size);
  ASSERT_GT(page, 1);
  {
    std::fstream f(db_path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp((page - 1) * page_size);
    cv::RNG rng(7);
    std::string junk(4096, '\0');
    for (char& c : junk) c = static_cast<char>(rng.uniform(0, 256));
    f.write(junk.data(), static_cast<std::streamsize>(std::min<int64_t>(4096, page_size)));
  }
  SessionReader reader;
  const Status s = reader.Open(dir);
  ASSERT_FALSE(s.ok()) << "a damaged database opened";
  EXPECT_TRUE(Has(s.message(), db_path + ": damaged")) << s.message();
}

TEST(SessionBadInput, XoredBytesInAChunksVideoAreDamageNamingFileAndFrame) {
  // Before: the damaged video decoded to other pixels without a word, and
  // replay reported them as ordinary "frames differ".
  const std::string dir = FreshTempDir("damaged-video");
  ASSERT_TRUE(WriteTinySession(dir, 30).ok());
  SessionReader probe;
  ASSERT_TRUE(probe.Open(dir).ok());
  const std::string file = probe.storage() == FrameStorage::kFfv1Matroska ? dir + "/left/c000000.mkv"
                                                                          : dir + "/left/" + PngFileName(15);
  {
    std::string bytes;
    {
      std::ifstream in(file, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    // Inside the frames' data, well past the container's headers.
    for (size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] ^= 0x5a;
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  }
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  Status failure;
  for (size_t i = 0; i < reader.frames().size() && failure.ok(); ++i) {
    StereoFrame f;
    failure = reader.ReadFrame(i, &f);
  }
  ASSERT_FALSE(failure.ok()) << "the damaged video read as it was recorded";
  EXPECT_TRUE(Has(failure.message(), file)) << failure.message();
  EXPECT_TRUE(Has(failure.message(), "damaged: frame ") || Has(failure.message(), "truncated") ||
              Has(failure.message(), "does not decode"))
      << failure.message();
}

TEST(SessionBadInput, ASessionOfNoFramesDoesNotReplayAsIdentical) {
  // Before: ReplaySession compared nothing and reported "identical" (exit 0).
  const std::string dir = FreshTempDir("no-frames");
  ASSERT_TRUE(WriteTinySession(dir, 0).ok());
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  ReplayReport report;
  const Status s = ReplaySession(&reader, &report);
  ASSERT_FALSE(s.ok()) << "a session of no frames replayed";
  EXPECT_TRUE(Has(s.message(), "holds no frames")) << s.message();
}

TEST(SessionBadInput, MissingStreamIsNamed) {
  const std::string dir = FreshTempDir("session_nostream");
  ASSERT_TRUE(WriteTinySession(dir, 2).ok());
  fs::remove_all(dir + "/right");
  SessionReader reader;
  const Status s = reader.Open(dir);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Has(s.message(), dir + "/right: missing")) << s.message();
}

TEST(SessionBadInput, FolderThatIsNotASession) {
  const std::string dir = FreshTempDir("session_notasession");
  std::ofstream(dir + "/notes.txt") << "hello";
  SessionReader reader;
  Status s = reader.Open(dir);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Has(s.message(), dir + ": not a session")) << s.message();
  // A file called session.sqlite that is not a database.
  std::ofstream(dir + "/session.sqlite") << "not a database at all, just text that goes on for a while";
  s = reader.Open(dir);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Has(s.message(), dir + "/session.sqlite")) << s.message();
  s = reader.Open(dir + "/nowhere");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Has(s.message(), "nowhere: not a folder")) << s.message();
}

TEST(SessionBadInput, RecordingIntoAFolderThatHoldsASessionIsRefused) {
  const std::string dir = FreshTempDir("session_twice");
  ASSERT_TRUE(WriteTinySession(dir, 2).ok());
  SessionWriter writer;
  const Status s = writer.Create(dir, testing::TinyMetadata());
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Has(s.message(), "already holds a session")) << s.message();
  // And the old session is untouched.
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  EXPECT_EQ(reader.frames().size(), 2u);
}

// Create()'s message for `dir`, tried as an unprivileged user: root writes
// into a read-only folder, so as root the attempt runs in a child process
// that drops to user and group "nobody" (65534) first.
std::string CreateMessageAsUser(const std::string& dir) {
  if (::geteuid() != 0) {
    SessionWriter writer;
    return writer.Create(dir, testing::TinyMetadata()).message();
  }
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(fds[0]);
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(2);
    SessionWriter writer;
    const std::string message = writer.Create(dir, testing::TinyMetadata()).message();
    if (::write(fds[1], message.data(), message.size()) < 0) ::_exit(3);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string message;
  char buf[256];
  ssize_t n = 0;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) message.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  return message;
}

TEST(SessionBadInput, ReadOnlyFolderIsRefused) {
  const std::string dir = FreshTempDir("session_readonly");
  ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);
  const std::string message = CreateMessageAsUser(dir);
  ::chmod(dir.c_str(), 0755);
  EXPECT_TRUE(Has(message, dir + ": the folder is not writable")) << "'" << message << "'";
  EXPECT_FALSE(fs::exists(dir + "/session.sqlite"));
}

TEST(SessionBadInput, TruncatedVideoNamesFileAndFrame) {
  const std::string dir = FreshTempDir("session_truncated");
  ASSERT_TRUE(WriteTinySession(dir, 30).ok());
  SessionReader probe;
  ASSERT_TRUE(probe.Open(dir).ok());
  if (probe.storage() != FrameStorage::kFfv1Matroska) GTEST_SKIP() << "this build stores PNG frames";
  const std::string chunk = dir + "/left/c000000.mkv";
  fs::resize_file(chunk, fs::file_size(chunk) / 3);
  SessionReader reader;
  ASSERT_TRUE(reader.Open(dir).ok());
  Status failure;
  for (size_t i = 0; i < reader.frames().size() && failure.ok(); ++i) {
    StereoFrame f;
    failure = reader.ReadFrame(i, &f);
  }
  ASSERT_FALSE(failure.ok()) << "a third of the video read as 30 frames";
  EXPECT_TRUE(Has(failure.message(), chunk)) << failure.message();
  EXPECT_TRUE(Has(failure.message(), "(frame ")) << failure.message();
}

// A full disk while recording, made with a file-size limit in a child
// process (writes then fail with EFBIG, as with ENOSPC): recording stops
// with a message, and every batch committed before stays readable.
TEST(SessionBadInput, FullDiskStopsRecordingCleanly) {
  const std::string dir = FreshTempDir("session_fulldisk");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(fds[0]);
    ::signal(SIGXFSZ, SIG_IGN);
    SessionWriterOptions options;
    options.max_batch_frames = 5;
    SessionWriter writer(options);
    if (!writer.Create(dir, testing::TinyMetadata()).ok()) ::_exit(2);
    const rlimit limit{600 * 1024, 600 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    std::string message = "no error";
    for (int i = 0; i < 2000; ++i) {
      StereoFrame f;
      FrameResult r;
      MakeFrame(i, &f, &r);
      const Status s = writer.Add(f, r);
      if (!s.ok()) {
        message = s.message();
        break;
      }
    }
    message = std::to_string(writer.frames_committed()) + "|" + message;
    if (::write(fds[1], message.data(), message.size()) < 0) ::_exit(3);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string message;
  char buf[512];
  ssize_t n = 0;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) message.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the recorder crashed: " << status;
  const size_t bar = message.find('|');
  ASSERT_NE(bar, std::string::npos) << message;
  const int committed = std::stoi(message.substr(0, bar));
  const std::string why = message.substr(bar + 1);
  EXPECT_NE(why, "no error");
  EXPECT_TRUE(Has(why, dir)) << why;  // names the file that could not be written
  ASSERT_GT(committed, 0) << why;
  SessionReader reader;
  const Status opened = reader.Open(dir);
  ASSERT_TRUE(opened.ok()) << opened.message();
  EXPECT_EQ(static_cast<int>(reader.frames().size()), committed) << why;
  ExpectFramesBitExact(dir, committed);
}

}  // namespace
}  // namespace heed
