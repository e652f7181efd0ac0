#include "engine/session/session_csv.h"

#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

#include "engine/session/sqlite_db.h"

namespace heed {
namespace {

// Shortest text that reads back as the same double (%.17g), so a plot of
// the CSV shows exactly what was recorded.
std::string Number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

Status SessionToCsv(const SessionReader& reader, std::string* csv) {
  if (reader.frames().empty()) return Status::Error(reader.dir() + ": the session has no frames to export");
  // column name -> (frame -> value); std::map keeps columns in a stable,
  // grouped order.
  std::map<std::string, std::map<int, double>> columns;
  const SqliteDb& db = reader.db();
  auto query = [&](const std::string& sql, const std::function<void(SqliteStatement&)>& row) -> Status {
    SqliteStatement st(db, sql);
    if (!st.ok()) return st.status();
    while (st.Step()) row(st);
    return st.status();
  };
  if (Status s = query("SELECT frame, block, trv, stimulus, relevant FROM relevance",
                       [&](SqliteStatement& st) {
                         const int f = static_cast<int>(st.Int(0));
                         const std::string b = std::to_string(st.Int(1));
                         columns["trv/" + b][f] = st.Double(2);
                         if (!st.IsNull(3)) columns["stimulus/" + b][f] = st.Double(3);
                         columns["relevant/" + b][f] = static_cast<double>(st.Int(4));
                       });
      !s.ok()) {
    return s;
  }
  if (Status s = query("SELECT frame, block, x, y, z FROM blocks WHERE ever_seen = 1",
                       [&](SqliteStatement& st) {
                         const int f = static_cast<int>(st.Int(0));
                         const std::string b = "block/" + std::to_string(st.Int(1)) + "/";
                         columns[b + "x"][f] = st.Double(2);
                         columns[b + "y"][f] = st.Double(3);
                         columns[b + "z"][f] = st.Double(4);
                       });
      !s.ok()) {
    return s;
  }
  if (Status s = query("SELECT frame, model, confidence FROM confidence",
                       [&](SqliteStatement& st) {
                         std::string model = st.Text(1);
                         for (char& ch : model) {
                           if (ch == ',') ch = ';';
                         }
                         columns["confidence/" + model][static_cast<int>(st.Int(0))] = st.Double(2);
                       });
      !s.ok()) {
    return s;
  }
  std::ostringstream out;
  out << "time";
  for (const auto& [name, values] : columns) out << ',' << name;
  out << '\n';
  for (const SessionFrame& f : reader.frames()) {
    out << Number(f.t_s);
    for (const auto& [name, values] : columns) {
      out << ',';
      const auto it = values.find(f.frame);
      if (it != values.end()) out << Number(it->second);
    }
    out << '\n';
  }
  *csv = out.str();
  return Status::Ok();
}

}  // namespace heed
