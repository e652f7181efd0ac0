#include "engine/task/review_folder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/core/nesting_depth.h"

namespace heed {

namespace {

namespace fs = std::filesystem;

const char kInfoFile[] = "review.json";
const char kRecognitionFile[] = "recognition.json";
const char kJournalFile[] = "edits.jsonl";

std::string Join(const std::string& dir, const char* file) { return (fs::path(dir) / file).string(); }

std::string Errno() { return std::strerror(errno); }

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// A new file's name is durable only once its directory is flushed.
Status SyncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Status::Error(dir + ": cannot open the folder to flush it: " + Errno());
  const bool ok = ::fsync(fd) == 0;
  const std::string why = ok ? "" : Errno();
  ::close(fd);
  if (!ok) return Status::Error(dir + ": cannot flush the folder: " + why);
  return Status::Ok();
}

Status ReadWholeFile(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot read: " + Errno());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": cannot read: " + Errno());
  *text = buffer.str();
  return Status::Ok();
}

Status ReadJsonFile(const std::string& path, nlohmann::json* json) {
  std::string text;
  Status status = ReadWholeFile(path, &text);
  if (!status.ok()) return status;
  if (const std::string deep = JsonNestingProblem(text); !deep.empty()) {
    return Status::Error(path + ": " + deep);
  }
  try {
    *json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(path + ": not JSON: " + e.what());
  }
  if (!json->is_object()) return Status::Error(path + ": expected a JSON object");
  return Status::Ok();
}

// The origin of the review: the recogniser's actions and registrations.
Status OriginFromRecognition(const nlohmann::json& j, const std::string& where, const std::string& name,
                             TaskDraft* draft) {
  if (!j.is_object()) return Status::Error(where + ": expected a recognition object");
  auto actions = j.find("actions");
  if (actions == j.end()) return Status::Error(where + ": actions: missing");
  if (!actions->is_array()) return Status::Error(where + ": actions: expected an array");
  std::vector<RecognizedAction> recognized;
  for (size_t i = 0; i < actions->size(); ++i) {
    RecognizedAction a;
    Status status =
        RecognizedActionFromJson((*actions)[i], where + ": actions[" + std::to_string(i) + "]", &a);
    if (!status.ok()) return status;
    recognized.push_back(std::move(a));
  }
  std::vector<RegistrationEvent> registrations;
  auto regs = j.find("registrations");
  if (regs != j.end()) {
    if (!regs->is_array()) return Status::Error(where + ": registrations: expected an array");
    for (size_t i = 0; i < regs->size(); ++i) {
      const nlohmann::json& r = (*regs)[i];
      const std::string at = where + ": registrations[" + std::to_string(i) + "]";
      if (!r.is_object() || !r.contains("block") || !r["block"].is_number_integer() ||
          r["block"].get<int64_t>() < 0) {
        return Status::Error(at + ": block: expected a block id");
      }
      RegistrationEvent event;
      event.block = r["block"].get<int>();
      if (r.contains("frame")) {
        if (!r["frame"].is_number_integer()) return Status::Error(at + ": frame: expected an integer");
        event.frame = r["frame"].get<int>();
      }
      if (r.contains("t")) {
        if (!r["t"].is_number()) return Status::Error(at + ": t: expected a number");
        event.t_s = r["t"].get<double>();
      }
      registrations.push_back(event);
    }
  }
  *draft = TaskDraft::FromRecognition(name, recognized, registrations);
  return Status::Ok();
}

Status InfoFromJson(const nlohmann::json& j, const std::string& where, ReviewInfo* info) {
  auto text = [&](const char* key, std::string* out) -> Status {
    if (!j.contains(key)) return Status::Error(where + ": " + key + ": missing");
    if (!j[key].is_string()) return Status::Error(where + ": " + key + ": expected a string");
    *out = j[key].get<std::string>();
    return Status::Ok();
  };
  std::string format;
  Status status = text("format", &format);
  if (!status.ok()) return status;
  if (format != kReviewFormat) {
    return Status::Error(where + ": format: \"" + format + "\" is not " + kReviewFormat);
  }
  ReviewInfo r;
  for (auto [key, out] : {std::pair<const char*, std::string*>{"source", &r.source_spec},
                          {"name", &r.name},
                          {"created", &r.created_utc}}) {
    status = text(key, out);
    if (!status.ok()) return status;
  }
  if (j.contains("options")) {
    if (!j["options"].is_object()) return Status::Error(where + ": options: expected an object");
    r.options = j["options"];
  }
  *info = std::move(r);
  return Status::Ok();
}

}  // namespace

ReviewFolder::~ReviewFolder() { Close(); }

ReviewFolder::ReviewFolder(ReviewFolder&& other) noexcept { *this = std::move(other); }

ReviewFolder& ReviewFolder::operator=(ReviewFolder&& other) noexcept {
  if (this != &other) {
    Close();
    dir_ = std::move(other.dir_);
    info_ = std::move(other.info_);
    recognition_ = std::move(other.recognition_);
    warnings_ = std::move(other.warnings_);
    fd_ = other.fd_;
    size_ = other.size_;
    lines_ = other.lines_;
    prepared_bytes_ = other.prepared_bytes_;
    prepared_lines_ = other.prepared_lines_;
    other.fd_ = -1;
  }
  return *this;
}

void ReviewFolder::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool ReviewFolder::IsReviewFolder(const std::string& dir) {
  std::error_code ec;
  return fs::is_regular_file(Join(dir, kInfoFile), ec);
}

Status ReviewFolder::Create(const std::string& dir, const ReviewInfo& info, const nlohmann::json& recognition,
                            ReviewFolder* out, TaskDraft* draft) {
  if (dir.empty()) return Status::Error("review folder: no folder given");
  if (!info.options.is_object()) return Status::Error(dir + ": review options must be an object");
  if (IsReviewFolder(dir)) {
    return Status::Error(dir + ": already holds a review (" + kInfoFile +
                         "); open it instead of creating it");
  }
  TaskDraft origin;
  Status status = OriginFromRecognition(recognition, "recognition", info.name, &origin);
  if (!status.ok()) return Status::Error(dir + ": " + status.message());

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create the review folder: " + ec.message());

  ReviewInfo written = info;
  written.created_utc = NowUtc();
  const nlohmann::json info_json = {{"format", kReviewFormat},
                                    {"source", written.source_spec},
                                    {"name", written.name},
                                    {"created", written.created_utc},
                                    {"options", written.options}};
  // The journal first, then recognition.json, review.json last: a folder
  // with a review.json is complete.
  const std::string journal = Join(dir, kJournalFile);
  const int fd = ::open(journal.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error(journal + ": cannot create: " + Errno());
  ReviewFolder folder;
  folder.fd_ = fd;
  if (::fsync(fd) != 0) return Status::Error(journal + ": cannot flush: " + Errno());
  status = WriteFileAtomically(Join(dir, kRecognitionFile), recognition.dump(1) + "\n");
  if (!status.ok()) return status;
  status = WriteFileAtomically(Join(dir, kInfoFile), info_json.dump(1) + "\n");
  if (!status.ok()) return status;
  status = SyncDirectory(dir);
  if (!status.ok()) return status;
  const std::string parent = fs::absolute(fs::path(dir)).lexically_normal().parent_path().string();
  if (!parent.empty()) SyncDirectory(parent);  // best effort: the folder's own name

  folder.dir_ = dir;
  folder.info_ = std::move(written);
  folder.recognition_ = recognition;
  *out = std::move(folder);
  *draft = std::move(origin);
  return Status::Ok();
}

Status ReviewFolder::Open(const std::string& dir, ReviewFolder* out, TaskDraft* draft) {
  if (!IsReviewFolder(dir)) {
    return Status::Error(dir + ": not a review folder (no " + std::string(kInfoFile) + ")");
  }
  ReviewFolder folder;
  folder.dir_ = dir;
  nlohmann::json info_json;
  Status status = ReadJsonFile(Join(dir, kInfoFile), &info_json);
  if (!status.ok()) return status;
  status = InfoFromJson(info_json, Join(dir, kInfoFile), &folder.info_);
  if (!status.ok()) return status;
  const std::string recognition_path = Join(dir, kRecognitionFile);
  status = ReadJsonFile(recognition_path, &folder.recognition_);
  if (!status.ok()) return status;
  TaskDraft rebuilt;
  status = OriginFromRecognition(folder.recognition_, recognition_path, folder.info_.name, &rebuilt);
  if (!status.ok()) return status;

  const std::string journal = Join(dir, kJournalFile);
  const int fd = ::open(journal.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd < 0) return Status::Error(journal + ": cannot open: " + Errno());
  folder.fd_ = fd;
  std::string text;
  status = ReadWholeFile(journal, &text);
  if (!status.ok()) return status;

  size_t begin = 0;
  int line = 0;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    ++line;
    const std::string where = journal + ":" + std::to_string(line);
    if (end == std::string::npos) {
      // Append writes a line then fsyncs; a line without its newline was
      // never acknowledged, so dropping it loses nothing the teacher was
      // told was kept. Cut it so the next edit starts a line of its own.
      folder.warnings_.push_back(where + ": incomplete last line (" + std::to_string(text.size() - begin) +
                                 " bytes; the program stopped while writing it) dropped");
      if (::ftruncate(fd, static_cast<off_t>(begin)) != 0 || ::fsync(fd) != 0) {
        return Status::Error(journal + ": cannot cut the incomplete last line: " + Errno());
      }
      break;
    }
    const std::string content = text.substr(begin, end - begin);
    begin = end + 1;
    nlohmann::json j;
    if (const std::string deep = JsonNestingProblem(content); !deep.empty()) {
      return Status::Error(where + ": not a JSON edit: " + deep);
    }
    try {
      j = nlohmann::json::parse(content);
    } catch (const nlohmann::json::exception& e) {
      return Status::Error(where + ": not a JSON edit: " + e.what());
    }
    TaskEdit edit;
    status = TaskEditFromJson(j, where, &edit);
    if (!status.ok()) return status;
    status = rebuilt.Apply(edit);
    if (!status.ok()) return Status::Error(where + ": does not apply: " + status.message());
    folder.size_ = static_cast<long long>(begin);
    folder.lines_ = line;
  }
  *out = std::move(folder);
  *draft = std::move(rebuilt);
  return Status::Ok();
}

Status ReviewFolder::Append(const TaskEdit& edit) {
  Status status = Prepare({edit});
  if (!status.ok()) return status;
  return Commit();
}

std::string ReviewFolder::where() const { return Join(dir_, kJournalFile); }

Status ReviewFolder::Prepare(const std::vector<TaskEdit>& edits) {
  const std::string journal = where();
  if (fd_ < 0) return Status::Error(journal + ": the review folder is not open");
  if (prepared_lines_ > 0) return Status::Error(journal + ": an earlier edit is neither kept nor taken back");
  std::string lines;
  for (const TaskEdit& edit : edits) lines += TaskEditToJson(edit).dump() + "\n";
  size_t written = 0;
  while (written < lines.size()) {
    const ssize_t n = ::write(fd_, lines.data() + written, lines.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = Errno();
      // Leave no half line behind for the next edit to run into.
      if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) {
        return Status::Error(journal + ": cannot write an edit (" + why +
                             ") nor cut what was written: " + Errno());
      }
      return Status::Error(journal + ": cannot write an edit: " + why);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd_) != 0) {
    const std::string why = Errno();
    if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) {
      return Status::Error(journal + ": cannot flush an edit (" + why +
                           ") nor cut what was written: " + Errno());
    }
    return Status::Error(journal + ": cannot flush an edit: " + why);
  }
  prepared_bytes_ = static_cast<long long>(lines.size());
  prepared_lines_ = static_cast<int>(edits.size());
  return Status::Ok();
}

Status ReviewFolder::Commit() {
  size_ += prepared_bytes_;
  lines_ += prepared_lines_;
  prepared_bytes_ = 0;
  prepared_lines_ = 0;
  return Status::Ok();
}

void ReviewFolder::Abort() {
  if (prepared_lines_ == 0 || fd_ < 0) return;
  // Cut back to the whole lines kept before Prepare. Should the cut fail,
  // the lines stay counted as prepared and the next Prepare refuses: the
  // journal would hold edits the draft does not.
  if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) {
    ::fsync(fd_);
    prepared_bytes_ = 0;
    prepared_lines_ = 0;
  }
}

Status ReviewFolder::Apply(const TaskEdit& edit, TaskDraft* draft) {
  TaskDraft next = *draft;
  Status status = next.Apply(edit);
  if (!status.ok()) return status;
  status = Append(edit);
  if (!status.ok()) return status;
  *draft = std::move(next);
  return Status::Ok();
}

}  // namespace heed
