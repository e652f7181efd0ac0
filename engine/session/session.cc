#include "engine/session/session.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>

#include "engine/core/atomic_file.h"
#include "engine/core/nesting_depth.h"
#include "engine/pipeline/recognition_json.h"
#include "engine/pipeline/session_trace.h"
#include "engine/session/layout_json.h"

namespace heed {
namespace fs = std::filesystem;

namespace {

// Tables (docs/session-format.md). Per-frame series are in tables of their
// own so that SQL (and export-csv) can read one series without parsing the
// frame's whole trace; `frames.trace` keeps the exact stage outputs that
// replay compares against.
const char kSchema[] = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE chunks(chunk INTEGER PRIMARY KEY, first_frame INTEGER NOT NULL, frames INTEGER NOT NULL);
CREATE TABLE frames(frame INTEGER PRIMARY KEY, t_s REAL NOT NULL, t_left_s REAL NOT NULL,
  t_right_s REAL NOT NULL, unsynced INTEGER NOT NULL, gap INTEGER NOT NULL DEFAULT 0,
  chunk INTEGER NOT NULL, chunk_index INTEGER NOT NULL, trace TEXT NOT NULL,
  digest_left INTEGER, digest_right INTEGER);
CREATE TABLE detections(frame INTEGER NOT NULL, camera INTEGER NOT NULL, tag INTEGER NOT NULL,
  center_x REAL, center_y REAL, corners TEXT, decision_margin REAL, hamming INTEGER);
CREATE TABLE blocks(frame INTEGER NOT NULL, block INTEGER NOT NULL, x REAL, y REAL, z REAL,
  vx REAL, vy REAL, vz REAL, seen_by INTEGER, stale INTEGER, interpolated INTEGER,
  ever_seen INTEGER, PRIMARY KEY(frame, block));
CREATE TABLE saliency(frame INTEGER NOT NULL, camera INTEGER NOT NULL, mean REAL, max REAL,
  PRIMARY KEY(frame, camera));
CREATE TABLE relevance(frame INTEGER NOT NULL, block INTEGER NOT NULL, trv REAL, stimulus REAL,
  relevant INTEGER, registered INTEGER, PRIMARY KEY(frame, block));
CREATE TABLE confidence(frame INTEGER NOT NULL, model TEXT NOT NULL, confidence REAL,
  PRIMARY KEY(frame, model));
CREATE TABLE actions(seq INTEGER PRIMARY KEY, script TEXT NOT NULL, begin_frame INTEGER,
  end_frame INTEGER, lead_frame INTEGER, confidence REAL, final INTEGER NOT NULL);
CREATE TABLE registrations(block INTEGER NOT NULL, frame INTEGER NOT NULL, t_s REAL);
CREATE TABLE edits(seq INTEGER PRIMARY KEY AUTOINCREMENT, time_utc TEXT NOT NULL,
  kind TEXT NOT NULL, detail TEXT NOT NULL);
CREATE TRIGGER edits_no_update BEFORE UPDATE ON edits
  BEGIN SELECT RAISE(ABORT, 'the edit log is append-only'); END;
CREATE TRIGGER edits_no_delete BEFORE DELETE ON edits
  BEGIN SELECT RAISE(ABORT, 'the edit log is append-only'); END;
)sql";

std::string UtcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

Status SetMeta(const SqliteDb& db, const std::string& key, const std::string& value) {
  SqliteStatement st(db, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)");
  if (!st.ok()) return st.status();
  st.Bind(1, key);
  st.Bind(2, value);
  return st.Run();
}

Status InsertAction(const SqliteDb& db, const RecognizedAction& a, bool final_list) {
  SqliteStatement st(db,
                     "INSERT INTO actions(script, begin_frame, end_frame, lead_frame, confidence, final) "
                     "VALUES(?, ?, ?, ?, ?, ?)");
  if (!st.ok()) return st.status();
  st.Bind(1, a.ToString());
  st.Bind(2, static_cast<int64_t>(a.begin_frame));
  st.Bind(3, static_cast<int64_t>(a.end_frame));
  st.Bind(4, static_cast<int64_t>(a.lead_frame));
  st.Bind(5, a.peak_confidence);
  st.Bind(6, static_cast<int64_t>(final_list ? 1 : 0));
  return st.Run();
}

Status InsertConfidences(const SqliteDb& db, const HammerFrame& h) {
  if (h.frame < 0) return Status::Ok();
  SqliteStatement st(db, "INSERT OR REPLACE INTO confidence(frame, model, confidence) VALUES(?, ?, ?)");
  if (!st.ok()) return st.status();
  for (const auto& [model, confidence] : h.confidence) {
    st.Bind(1, static_cast<int64_t>(h.frame));
    st.Bind(2, model);
    st.Bind(3, confidence);
    if (Status s = st.Run(); !s.ok()) return s;
  }
  return Status::Ok();
}

bool Contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

bool IsSessionFolder(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / kSessionDatabaseName, ec);
}

Status AppendSessionEdit(const std::string& dir, const std::string& kind, const nlohmann::json& detail) {
  const std::string db_path = dir + "/" + kSessionDatabaseName;
  if (!IsSessionFolder(dir))
    return Status::Error(dir + ": not a session (no " + kSessionDatabaseName + " in it)");
  SqliteDb db;
  if (Status s = db.Open(db_path, false, false); !s.ok()) return s;
  // The recorder may be committing a batch: wait for it rather than fail.
  sqlite3_busy_timeout(db.handle(), 5000);
  if (Status s = db.Exec("PRAGMA synchronous=FULL;"); !s.ok()) return s;
  return InsertSessionEdit(db, kind, detail);
}

Status InsertSessionEdit(const SqliteDb& db, const std::string& kind, const nlohmann::json& detail) {
  SqliteStatement st(db, "INSERT INTO edits(time_utc, kind, detail) VALUES(?, ?, ?)");
  if (!st.ok()) return Status::Error(db.path() + ": not a session database (" + st.status().message() + ")");
  st.Bind(1, UtcNow());
  st.Bind(2, kind);
  st.Bind(3, detail.dump());
  return st.Run();
}

bool SessionWriterOptions::Check(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(batch_s > 0 && batch_s <= 1.0))
    return fail("batch_s must be in (0, 1] seconds, got " + std::to_string(batch_s));
  if (max_batch_frames < 0)
    return fail("max_batch_frames must be >= 0, got " + std::to_string(max_batch_frames));
  if (!(max_pair_skew_s >= 0)) return fail("max_pair_skew_s must be >= 0");
  return true;
}

// The frames of the batch being gathered.
struct SessionWriter::Pending {
  struct Row {
    StereoFrame times;                    // images not kept: they are in the chunk writers
    std::array<int64_t, 2> digest{0, 0};  // ImageDigest of each camera's image
    std::string trace;
    FrameResult result;
  };
  std::vector<Row> rows;
  double first_t_s = 0;
};

SessionWriter::SessionWriter(SessionWriterOptions options)
    : options_(options), pending_(std::make_unique<Pending>()) {
  std::string error;
  if (!options_.Check(&error)) throw std::invalid_argument("SessionWriterOptions: " + error);
}

SessionWriter::~SessionWriter() = default;

Status SessionWriter::Fail(Status s) {
  failed_ = true;
  failure_ = s;
  return s;
}

Status SessionWriter::Create(const std::string& dir, const SessionMetadata& metadata) {
  dir_ = dir;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    return Fail(Status::Error(dir + ": exists and is not a folder"));
  if (!fs::exists(dir, ec) && !fs::create_directories(dir, ec)) {
    return Fail(Status::Error(dir + ": cannot create the session folder: " + ec.message()));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    return Fail(
        Status::Error(dir + ": the folder is not writable (read-only?); cannot record a session there"));
  }
  const std::string db_path = dir + "/" + kSessionDatabaseName;
  if (fs::exists(db_path, ec))
    return Fail(Status::Error(dir + ": already holds a session; record into a new folder"));
  for (const char* camera : kCameraFolders) {
    const std::string sub = dir + "/" + camera;
    if (!fs::exists(sub, ec) && !fs::create_directory(sub, ec)) {
      return Fail(Status::Error(sub + ": cannot create: " + ec.message()));
    }
  }
  storage_ = options_.force_png ? FrameStorage::kPng : DetectLosslessStorage(dir, &storage_note_);
  if (options_.force_png) storage_note_ = "PNG frames asked for";
  for (int c = 0; c < 2; ++c) {
    chunks_[c] = std::make_unique<ChunkWriter>(dir + "/" + kCameraFolders[c], storage_, metadata.fps);
  }
  if (Status s = db_.Open(db_path, true, false); !s.ok()) return Fail(s);
  // WAL: readers (the GUI, a replay) never block the recorder; FULL: a
  // committed batch survives a power loss, not only a crash.
  if (Status s = db_.Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;"); !s.ok()) return Fail(s);
  if (Status s = db_.Exec(std::string("BEGIN;") + kSchema); !s.ok()) return Fail(s);
  const std::pair<std::string, std::string> meta[] = {
      {"schema_version", std::to_string(kSessionSchemaVersion)},
      {"created_utc", UtcNow()},
      {"source", metadata.source},
      {"fps", nlohmann::json(metadata.fps).dump()},
      {"storage", FrameStorageName(storage_)},
      {"layout", DeskLayoutToJson(metadata.layout).dump()},
      {"ablation", metadata.ablation},
      {"parameters", metadata.parameters.dump()},
      {"finished", "0"},
  };
  for (const auto& [key, value] : meta) {
    if (Status s = SetMeta(db_, key, value); !s.ok()) return Fail(s);
  }
  if (Status s = db_.Exec("COMMIT;"); !s.ok()) return Fail(s);
  if (Status s = SyncPath(dir); !s.ok()) return Fail(s);
  for (auto& w : chunks_) w->Begin(chunk_);
  return Status::Ok();
}

Status SessionWriter::Add(const StereoFrame& frame, const FrameResult& result) {
  if (failed_) return failure_;
  if (!db_.is_open()) return Status::Error("SessionWriter::Add before Create");
  Pending& p = *pending_;
  if (!p.rows.empty()) {
    const bool too_long = frame.t_s[0] - p.first_t_s >= options_.batch_s - 1e-9;
    const bool too_many =
        options_.max_batch_frames > 0 && static_cast<int>(p.rows.size()) >= options_.max_batch_frames;
    if (too_long || too_many) {
      if (Status s = CommitBatch(); !s.ok()) return s;
    }
  }
  if (p.rows.empty()) p.first_t_s = frame.t_s[0];
  for (int c = 0; c < 2; ++c) {
    // A camera's gap is stored as a gap: no pixels, the frame's flag.
    if (frame.missing[c]) continue;
    if (Status s = chunks_[c]->Write(frame.index, frame.image[c]); !s.ok()) return Fail(s);
  }
  Pending::Row row;
  for (int c = 0; c < 2; ++c) {
    if (!frame.missing[c]) row.digest[c] = ImageDigest(frame.image[c]);
  }
  row.times.index = frame.index;
  row.times.t_s = frame.t_s;
  row.times.missing = frame.missing;
  if (frame.missing[0] || frame.missing[1]) ++gap_frames_;
  if (std::abs(frame.t_s[0] - frame.t_s[1]) > options_.max_pair_skew_s) ++unsynced_frames_;
  row.trace = FrameResultToTraceJson(result).dump();
  row.result = result;
  row.result.image = {};
  row.result.saliency = {};
  // Saliency summaries only: the maps themselves can be recomputed.
  for (int c = 0; c < 2; ++c) {
    if (!result.saliency[c].empty()) {
      double lo = 0, hi = 0;
      cv::minMaxLoc(result.saliency[c], &lo, &hi);
      row.result.saliency[c] = (cv::Mat_<double>(1, 2) << cv::mean(result.saliency[c])[0], hi);
    }
  }
  p.rows.push_back(std::move(row));
  return Status::Ok();
}

Status SessionWriter::CommitBatch() {
  Pending& p = *pending_;
  if (p.rows.empty()) return Status::Ok();
  // Pixels first: a committed row must never point at a frame not on disk.
  for (auto& w : chunks_) {
    if (Status s = w->End(); !s.ok()) return Fail(s);
  }
  if (Status s = db_.Exec("BEGIN;"); !s.ok()) return Fail(s);
  auto rollback = [&](Status s) {
    db_.Exec("ROLLBACK;");
    return Fail(s);
  };
  SqliteStatement chunk(db_, "INSERT INTO chunks(chunk, first_frame, frames) VALUES(?, ?, ?)");
  SqliteStatement frame(
      db_,
      "INSERT INTO frames(frame, t_s, t_left_s, t_right_s, unsynced, gap, chunk, chunk_index, "
      "trace, digest_left, digest_right) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  SqliteStatement det(
      db_,
      "INSERT INTO detections(frame, camera, tag, center_x, center_y, corners, decision_margin, "
      "hamming) VALUES(?, ?, ?, ?, ?, ?, ?, ?)");
  SqliteStatement block(db_,
                        "INSERT INTO blocks(frame, block, x, y, z, vx, vy, vz, seen_by, stale, interpolated, "
                        "ever_seen) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  SqliteStatement sal(db_, "INSERT INTO saliency(frame, camera, mean, max) VALUES(?, ?, ?, ?)");
  SqliteStatement rel(db_,
                      "INSERT INTO relevance(frame, block, trv, stimulus, relevant, registered) "
                      "VALUES(?, ?, ?, ?, ?, ?)");
  SqliteStatement reg(db_, "INSERT INTO registrations(block, frame, t_s) VALUES(?, ?, ?)");
  for (SqliteStatement* st : {&chunk, &frame, &det, &block, &sal, &rel, &reg}) {
    if (!st->ok()) return rollback(st->status());
  }
  chunk.Bind(1, static_cast<int64_t>(chunk_));
  chunk.Bind(2, static_cast<int64_t>(p.rows.front().times.index));
  chunk.Bind(3, static_cast<int64_t>(p.rows.size()));
  if (Status s = chunk.Run(); !s.ok()) return rollback(s);
  for (size_t i = 0; i < p.rows.size(); ++i) {
    const Pending::Row& row = p.rows[i];
    const FrameResult& r = row.result;
    const int64_t f = row.times.index;
    frame.Bind(1, f);
    frame.Bind(2, r.t_s);
    frame.Bind(3, row.times.t_s[0]);
    frame.Bind(4, row.times.t_s[1]);
    frame.Bind(
        5, static_cast<int64_t>(std::abs(row.times.t_s[0] - row.times.t_s[1]) > options_.max_pair_skew_s));
    frame.Bind(6, static_cast<int64_t>((row.times.missing[0] ? 1 : 0) | (row.times.missing[1] ? 2 : 0)));
    frame.Bind(7, static_cast<int64_t>(chunk_));
    frame.Bind(8, static_cast<int64_t>(i));
    frame.Bind(9, row.trace);
    for (int c = 0; c < 2; ++c) {
      if (row.times.missing[c]) {
        frame.BindNull(10 + c);
      } else {
        frame.Bind(10 + c, row.digest[c]);
      }
    }
    if (Status s = frame.Run(); !s.ok()) return rollback(s);
    for (int c = 0; c < 2; ++c) {
      for (const TagDetection& d : r.detections[c]) {
        nlohmann::json corners = nlohmann::json::array();
        for (const auto& p2 : d.corners_px) corners.push_back({p2.x(), p2.y()});
        det.Bind(1, f);
        det.Bind(2, static_cast<int64_t>(c));
        det.Bind(3, static_cast<int64_t>(d.id));
        det.Bind(4, d.center_px.x());
        det.Bind(5, d.center_px.y());
        det.Bind(6, corners.dump());
        det.Bind(7, d.decision_margin);
        det.Bind(8, static_cast<int64_t>(d.hamming));
        if (Status s = det.Run(); !s.ok()) return rollback(s);
      }
      if (!r.saliency[c].empty()) {
        sal.Bind(1, f);
        sal.Bind(2, static_cast<int64_t>(c));
        sal.Bind(3, r.saliency[c].at<double>(0, 0));
        sal.Bind(4, r.saliency[c].at<double>(0, 1));
        if (Status s = sal.Run(); !s.ok()) return rollback(s);
      }
    }
    for (const TrackedBlock& b : r.world.blocks) {
      block.Bind(1, f);
      block.Bind(2, static_cast<int64_t>(b.id));
      const double v[6] = {b.position_in_world.x(), b.position_in_world.y(), b.position_in_world.z(),
                           b.velocity_mps.x(),      b.velocity_mps.y(),      b.velocity_mps.z()};
      for (int k = 0; k < 6; ++k) {
        if (b.ever_seen) {
          block.Bind(3 + k, v[k]);
        } else {
          block.BindNull(3 + k);
        }
      }
      block.Bind(9, static_cast<int64_t>(b.seen_by));
      block.Bind(10, static_cast<int64_t>(b.stale));
      block.Bind(11, static_cast<int64_t>(b.interpolated));
      block.Bind(12, static_cast<int64_t>(b.ever_seen));
      if (Status s = block.Run(); !s.ok()) return rollback(s);
    }
    for (const auto& [id, trv] : r.relevance.trv) {
      rel.Bind(1, f);
      rel.Bind(2, static_cast<int64_t>(id));
      rel.Bind(3, trv);
      const auto stim = r.relevance.stimulus.find(id);
      if (stim != r.relevance.stimulus.end()) {
        rel.Bind(4, stim->second);
      } else {
        rel.BindNull(4);
      }
      rel.Bind(5, static_cast<int64_t>(Contains(r.relevance.relevant, id)));
      rel.Bind(6, static_cast<int64_t>(Contains(r.relevance.registered, id)));
      if (Status s = rel.Run(); !s.ok()) return rollback(s);
    }
    for (const RegistrationEvent& e : r.relevance.new_registrations) {
      reg.Bind(1, static_cast<int64_t>(e.block));
      reg.Bind(2, static_cast<int64_t>(e.frame));
      reg.Bind(3, e.t_s);
      if (Status s = reg.Run(); !s.ok()) return rollback(s);
    }
    if (Status s = InsertConfidences(db_, r.hammer); !s.ok()) return rollback(s);
    for (const RecognizedAction& a : r.hammer.recorded) {
      if (Status s = InsertAction(db_, a, false); !s.ok()) return rollback(s);
    }
  }
  if (Status s = db_.Exec("COMMIT;"); !s.ok()) return rollback(s);
  frames_committed_ += static_cast<int>(p.rows.size());
  p.rows.clear();
  ++chunk_;
  for (auto& w : chunks_) w->Begin(chunk_);
  return Status::Ok();
}

Status SessionWriter::Finish(const RecognitionSummary& summary,
                             const std::vector<HammerFrame>& final_frames) {
  if (failed_) return failure_;
  if (Status s = CommitBatch(); !s.ok()) return s;
  if (Status s = db_.Exec("BEGIN;"); !s.ok()) return Fail(s);
  auto rollback = [&](Status s) {
    db_.Exec("ROLLBACK;");
    return Fail(s);
  };
  for (const HammerFrame& h : final_frames) {
    if (Status s = InsertConfidences(db_, h); !s.ok()) return rollback(s);
  }
  // The recogniser inserts resolved actions at their place in lead order,
  // so the final list replaces the as-recorded one.
  if (Status s = db_.Exec("DELETE FROM actions;"); !s.ok()) return rollback(s);
  for (const RecognizedAction& a : summary.actions) {
    if (Status s = InsertAction(db_, a, true); !s.ok()) return rollback(s);
  }
  if (Status s = SetMeta(db_, "summary", RecognitionSummaryToJson(summary).dump()); !s.ok())
    return rollback(s);
  if (Status s = SetMeta(db_, "finished", "1"); !s.ok()) return rollback(s);
  if (Status s = SetMeta(db_, "finished_utc", UtcNow()); !s.ok()) return rollback(s);
  if (Status s = db_.Exec("COMMIT;"); !s.ok()) return rollback(s);
  // A finished session is one plain file, readable from read-only media.
  if (Status s = db_.Exec("PRAGMA journal_mode=DELETE;"); !s.ok()) return Fail(s);
  return Status::Ok();
}

Status SessionWriter::AppendEdit(const std::string& kind, const nlohmann::json& detail) {
  if (!db_.is_open()) return Status::Error("SessionWriter::AppendEdit before Create");
  return InsertSessionEdit(db_, kind, detail);
}

namespace {

// SQLite's own check of every page, index and record (PRAGMA
// integrity_check): "ok", or the first problems it finds. A database too
// damaged to run it at all (a ruined header or schema page) is damaged too.
Status CheckIntegrity(const SqliteDb& db) {
  SqliteStatement st(db, "PRAGMA integrity_check(5)");
  if (!st.ok())
    return Status::Error(db.path() + ": damaged (SQLite cannot read it: " + st.status().message() + ")");
  std::vector<std::string> problems;
  while (st.Step()) {
    const std::string line = st.Text(0);
    if (line != "ok") problems.push_back(line);
  }
  if (!st.status().ok()) {
    return Status::Error(db.path() + ": damaged (SQLite's integrity check stops: " + st.status().message() +
                         ")");
  }
  if (problems.empty()) return Status::Ok();
  std::string text;
  for (const std::string& p : problems) text += (text.empty() ? "" : "; ") + p;
  return Status::Error(db.path() + ": damaged (SQLite's integrity check: " + text + ")");
}

}  // namespace

int64_t ImageDigest(const cv::Mat& image) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  auto mix = [&h](uint64_t word) {
    h ^= word;
    h *= 1099511628211ull;  // FNV prime
  };
  mix(static_cast<uint64_t>(image.rows));
  mix(static_cast<uint64_t>(image.cols));
  mix(static_cast<uint64_t>(image.type()));
  const size_t row_bytes = image.cols * image.elemSize();
  for (int r = 0; r < image.rows; ++r) {
    const uchar* p = image.ptr<uchar>(r);
    size_t i = 0;
    for (; i + 8 <= row_bytes; i += 8) {
      uint64_t w;
      std::memcpy(&w, p + i, 8);
      mix(w);
    }
    uint64_t tail = 0;
    std::memcpy(&tail, p + i, row_bytes - i);
    mix(tail);
  }
  return static_cast<int64_t>(h);
}

Status SessionReader::Open(const std::string& dir) {
  dir_ = dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::Error(dir + ": not a folder");
  const std::string db_path = dir + "/" + kSessionDatabaseName;
  if (!fs::is_regular_file(db_path, ec)) {
    return Status::Error(dir + ": not a session (no " + std::string(kSessionDatabaseName) + " in it)");
  }
  // Read-write when possible: a session cut off by a crash still has its
  // write-ahead log, which SQLite folds in on open.
  const bool writable = ::access(dir.c_str(), W_OK) == 0 && ::access(db_path.c_str(), W_OK) == 0;
  if (Status s = db_.Open(db_path, false, !writable); !s.ok()) return s;
  // Damage first: a page of random bytes in a table the replay does not
  // compare (blocks) read as "identical" before the database was checked.
  if (Status s = CheckIntegrity(db_); !s.ok()) return s;
  std::map<std::string, std::string> meta;
  {
    SqliteStatement st(db_, "SELECT key, value FROM meta");
    if (!st.ok()) return Status::Error(db_path + ": not a session database (" + st.status().message() + ")");
    while (st.Step()) meta[st.Text(0)] = st.Text(1);
    if (!st.status().ok())
      return Status::Error(db_path + ": not a session database (" + st.status().message() + ")");
  }
  if (!meta.count("schema_version"))
    return Status::Error(db_path + ": not a session database (no schema_version)");
  // The whole value is a decimal number: std::stoi alone read "2abc" as 2.
  const std::string& version_text = meta["schema_version"];
  int version = 0;
  const bool digits = !version_text.empty() && version_text.size() <= 9 &&
                      version_text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) {
    return Status::Error(db_path + ": schema_version '" + version_text + "' is not a number");
  }
  version = std::stoi(version_text);
  if (version > kSessionSchemaVersion) {
    return Status::Error(db_path + ": schema version " + std::to_string(version) +
                         " is newer than this build reads (" + std::to_string(kSessionSchemaVersion) +
                         "); open it with a newer heed");
  }
  if (version < 1)
    return Status::Error(db_path + ": schema version " + std::to_string(version) + " is not valid");
  schema_version_ = version;
  held_at_ = {-1, -1};
  if (!ParseFrameStorage(meta["storage"], &storage_)) {
    return Status::Error(db_path + ": unknown frame storage '" + meta["storage"] + "'");
  }
  metadata_.source = meta["source"];
  metadata_.ablation = meta["ablation"];
  for (const char* key : {"fps", "layout", "summary", "parameters"}) {
    // find, not [], so that a key an unfinished session has not written yet
    // (summary, parameters) stays missing.
    const auto it = meta.find(key);
    if (it == meta.end()) continue;
    if (const std::string deep = JsonNestingProblem(it->second); !deep.empty()) {
      return Status::Error(db_path + ": meta '" + key + "' is corrupt: " + deep);
    }
  }
  try {
    metadata_.fps = nlohmann::json::parse(meta["fps"]).get<double>();
    if (Status s = DeskLayoutFromJson(nlohmann::json::parse(meta["layout"]), db_path, &metadata_.layout);
        !s.ok()) {
      return s;
    }
    summary_ = meta.count("summary") ? nlohmann::json::parse(meta["summary"]) : nlohmann::json();
    metadata_.parameters =
        meta.count("parameters") ? nlohmann::json::parse(meta["parameters"]) : nlohmann::json::object();
    if (!metadata_.parameters.is_object())
      return Status::Error(db_path + ": meta 'parameters' is not an object");
  } catch (const std::exception& e) {
    return Status::Error(db_path + ": meta is corrupt: " + e.what());
  }
  finished_ = meta["finished"] == "1";
  for (int c = 0; c < 2; ++c) {
    const std::string sub = dir + "/" + kCameraFolders[c];
    if (!fs::is_directory(sub, ec)) {
      return Status::Error(sub + ": missing (the " + kCameraFolders[c] + " camera's stream of the session)");
    }
    readers_[c] = std::make_unique<ChunkReader>(sub, storage_);
  }
  frames_.clear();
  // Version 1 has no gaps: every frame holds both cameras' images.
  SqliteStatement st(db_, std::string("SELECT frame, t_s, t_left_s, t_right_s, unsynced, ") +
                              (version >= 2 ? "gap" : "0") + ", chunk, chunk_index, trace, " +
                              (version >= 3 ? "digest_left, digest_right" : "NULL, NULL") +
                              " FROM frames ORDER BY frame");
  if (!st.ok()) return st.status();
  while (st.Step()) {
    SessionFrame f;
    f.frame = static_cast<int>(st.Int(0));
    f.t_s = st.Double(1);
    f.t_camera_s = {st.Double(2), st.Double(3)};
    f.unsynced = st.Int(4) != 0;
    const int64_t gap = st.Int(5);
    f.missing = {(gap & 1) != 0, (gap & 2) != 0};
    f.chunk = static_cast<int>(st.Int(6));
    f.chunk_index = static_cast<int>(st.Int(7));
    f.trace = st.Text(8);
    for (int c = 0; c < 2; ++c) {
      if (!st.IsNull(9 + c)) f.digest[c] = st.Int(9 + c);
    }
    frames_.push_back(std::move(f));
  }
  if (!st.status().ok()) return st.status();
  // Each camera's place in its chunk file skips its gap frames.
  std::array<int, 2> in_chunk{0, 0};
  for (size_t i = 0; i < frames_.size(); ++i) {
    SessionFrame& f = frames_[i];
    if (i == 0 || frames_[i - 1].chunk != f.chunk) in_chunk = {0, 0};
    for (int c = 0; c < 2; ++c) {
      f.camera_index[c] = in_chunk[c];
      if (!f.missing[c]) ++in_chunk[c];
    }
    if (i == 0 && (f.missing[0] || f.missing[1])) {
      return Status::Error(db_path + ": frame " + std::to_string(f.frame) +
                           " is a camera gap but is the first frame (no image to hold)");
    }
    if (f.missing[0] && f.missing[1]) {
      return Status::Error(db_path + ": frame " + std::to_string(f.frame) + " has both cameras missing");
    }
  }
  if (storage_ == FrameStorage::kFfv1Matroska) {
    // Every chunk a committed row points at must be there.
    std::array<std::set<int>, 2> chunks;
    for (const SessionFrame& f : frames_) {
      for (int c = 0; c < 2; ++c) {
        if (!f.missing[c]) chunks[c].insert(f.chunk);
      }
    }
    for (int c = 0; c < 2; ++c) {
      for (int chunk : chunks[c]) {
        const std::string path = dir + "/" + kCameraFolders[c] + "/" + ChunkFileName(chunk);
        if (!fs::is_regular_file(path, ec))
          return Status::Error(path + ": missing (a committed batch's video)");
      }
    }
  }
  const std::string n = std::to_string(frames_.size());
  message_ = finished_ ? dir + ": " + n + " frames"
                       : dir + ": not finished (cut off by a crash?): " + n +
                             " frames recovered, up to the last committed batch";
  return Status::Ok();
}

Status SessionReader::ReadFrame(size_t i, StereoFrame* frame) {
  if (i >= frames_.size()) return Status::Error(dir_ + ": no frame " + std::to_string(i));
  const SessionFrame& f = frames_[i];
  StereoFrame out;
  out.index = f.frame;
  out.t_s = f.t_camera_s;
  out.missing = f.missing;
  for (int c = 0; c < 2; ++c) {
    // A gap holds the camera's last image before it, as the live source
    // gave it to the pipeline (StereoFrame::missing).
    long at = static_cast<long>(i);
    while (at > 0 && frames_[at].missing[c]) --at;
    if (held_at_[c] != at) {
      const SessionFrame& g = frames_[at];
      if (Status s = readers_[c]->Read(g.chunk, g.camera_index[c], g.frame, &held_[c]); !s.ok()) return s;
      // A damaged video still decodes, to other pixels: the stored digest
      // tells damage from a pipeline that changed.
      if (g.digest[c] && ImageDigest(held_[c]) != *g.digest[c]) {
        held_at_[c] = -1;
        return Status::Error(
            dir_ + "/" + kCameraFolders[c] + "/" +
            (storage_ == FrameStorage::kPng ? PngFileName(g.frame) : ChunkFileName(g.chunk)) +
            ": damaged: frame " + std::to_string(g.frame) +
            " does not decode to the image that was recorded (its digest differs)");
      }
      held_at_[c] = at;
    }
    out.image[c] = held_[c].clone();
  }
  *frame = std::move(out);
  return Status::Ok();
}

int SessionReader::gap_frames() const {
  int n = 0;
  for (const SessionFrame& f : frames_) n += (f.missing[0] || f.missing[1]) ? 1 : 0;
  return n;
}

int SessionReader::unsynced_frames() const {
  int n = 0;
  for (const SessionFrame& f : frames_) n += f.unsynced ? 1 : 0;
  return n;
}

Status SessionReader::ReadEdits(std::vector<SessionEdit>* edits) const {
  SqliteStatement st(db_, "SELECT seq, time_utc, kind, detail FROM edits ORDER BY seq");
  if (!st.ok()) return st.status();
  edits->clear();
  while (st.Step()) edits->push_back({static_cast<int>(st.Int(0)), st.Text(1), st.Text(2), st.Text(3)});
  return st.status();
}

}  // namespace heed
