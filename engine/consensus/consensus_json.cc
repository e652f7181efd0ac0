#include "engine/consensus/consensus_json.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace heed {

namespace {

using Json = nlohmann::json;
// Written in the order docs/consensus.md gives, for people reading files.
using OrderedJson = nlohmann::ordered_json;

OrderedJson SourceToJson(const ConsensusSource& s) {
  OrderedJson j;
  j["demonstration"] = s.demonstration;
  j["step"] = s.step;
  if (s.step < 0) {
    j["action"] = nullptr;
    return j;
  }
  j["action"] = s.action.ToString();
  j["confidence"] = s.confidence;
  j["margin"] = s.margin;
  j["weight"] = s.weight;
  j["frames"] = {{"begin", s.begin_frame}, {"end", s.end_frame}, {"lead", s.lead_frame}};
  return j;
}

// Reads typed members, keeping the first failure with its JSON path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  bool ok() const { return error_.empty(); }
  Status status() const { return ok() ? Status::Ok() : Status::Error(error_); }
  bool Fail(const std::string& where, const std::string& why) {
    if (ok()) error_ = source_ + ": " + where + ": " + why;
    return false;
  }
  const Json* Get(const Json& j, const std::string& key, const std::string& where, bool required = true) {
    if (!j.is_object()) {
      Fail(where, std::string("expected an object, got ") + j.type_name());
      return nullptr;
    }
    if (!j.contains(key)) {
      if (required) Fail(At(where, key), "missing");
      return nullptr;
    }
    return &j[key];
  }
  bool Int(const Json& j, const std::string& key, const std::string& where, int* out, long long min,
           long long max = 1000000000, bool required = true) {
    const Json* v = Get(j, key, where, required);
    if (!v) return ok();
    if (!v->is_number_integer() || v->get<long long>() < min || v->get<long long>() > max) {
      return Fail(At(where, key), "expected an integer " + std::to_string(min) + ".." + std::to_string(max) +
                                      ", got " + v->dump());
    }
    *out = v->get<int>();
    return true;
  }
  bool Number(const Json& j, const std::string& key, const std::string& where, double* out) {
    const Json* v = Get(j, key, where, false);
    if (!v) return ok();
    if (!v->is_number() || !std::isfinite(v->get<double>())) {
      return Fail(At(where, key), "expected a number, got " + v->dump());
    }
    *out = v->get<double>();
    return true;
  }
  bool String(const Json& j, const std::string& key, const std::string& where, std::string* out,
              bool required = true) {
    const Json* v = Get(j, key, where, required);
    if (!v) return ok();
    if (!v->is_string()) return Fail(At(where, key), std::string("expected a string, got ") + v->type_name());
    *out = v->get<std::string>();
    return true;
  }
  bool Action(const Json& j, const std::string& key, const std::string& where, TaskAction* out) {
    std::string text;
    if (!String(j, key, where, &text)) return false;
    if (Status s = ParseAction(text, out); !s.ok()) return Fail(At(where, key), s.message());
    return true;
  }
  const Json* Array(const Json& j, const std::string& key, const std::string& where, bool required = true) {
    const Json* v = Get(j, key, where, required);
    if (!v) return nullptr;
    if (!v->is_array()) {
      Fail(At(where, key), std::string("expected an array, got ") + v->type_name());
      return nullptr;
    }
    return v;
  }
  static std::string At(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }
  static std::string Index(const std::string& where, size_t i) {
    return where + "[" + std::to_string(i) + "]";
  }

 private:
  std::string source_;
  std::string error_;
};

bool ReadSource(const Json& j, const std::string& where, int demonstrations, Reader* r, ConsensusSource* s) {
  if (!r->Int(j, "demonstration", where, &s->demonstration, 0, demonstrations - 1) ||
      !r->Int(j, "step", where, &s->step, -1)) {
    return false;
  }
  if (s->step < 0) return true;
  if (!r->Action(j, "action", where, &s->action) || !r->Number(j, "confidence", where, &s->confidence) ||
      !r->Number(j, "margin", where, &s->margin) || !r->Number(j, "weight", where, &s->weight)) {
    return false;
  }
  if (const Json* f = r->Get(j, "frames", where, false)) {
    const std::string fw = Reader::At(where, "frames");
    if (!r->Int(*f, "begin", fw, &s->begin_frame, -1) || !r->Int(*f, "end", fw, &s->end_frame, -1) ||
        !r->Int(*f, "lead", fw, &s->lead_frame, -1)) {
      return false;
    }
  }
  return r->ok();
}

bool ReadSources(const Json& j, const std::string& key, const std::string& where, int demonstrations,
                 Reader* r, std::vector<ConsensusSource>* out) {
  const Json* a = r->Array(j, key, where, key == "sources");
  if (!a) return r->ok();
  for (size_t i = 0; i < a->size(); ++i) {
    ConsensusSource s;
    if (!ReadSource((*a)[i], Reader::Index(Reader::At(where, key), i), demonstrations, r, &s)) return false;
    out->push_back(s);
  }
  return true;
}

}  // namespace

std::string ConsensusToJson(const Consensus& c) {
  OrderedJson j;
  j["format"] = kConsensusFormat;
  j["demonstrations"] = OrderedJson::array();
  for (const DemonstrationInfo& d : c.demonstrations) {
    j["demonstrations"].push_back(
        {{"file", d.file}, {"kind", d.kind}, {"source", d.source}, {"steps", d.steps}});
  }
  j["script"] = c.Script();
  j["registered"] = c.registered;
  j["steps"] = OrderedJson::array();
  for (const ConsensusStep& s : c.steps) {
    OrderedJson step;
    step["action"] = s.action.ToString();
    step["agreement"] = s.agreement;
    step["of"] = s.of;
    step["question"] = s.question;
    step["sources"] = OrderedJson::array();
    for (const ConsensusSource& src : s.sources) step["sources"].push_back(SourceToJson(src));
    step["others"] = OrderedJson::array();
    for (const ConsensusSource& src : s.others) step["others"].push_back(SourceToJson(src));
    j["steps"].push_back(step);
  }
  j["outvoted"] = OrderedJson::array();
  for (const OutvotedColumn& o : c.outvoted) {
    OrderedJson oj;
    oj["before_step"] = o.before_step;
    oj["sources"] = OrderedJson::array();
    for (const ConsensusSource& src : o.sources) oj["sources"].push_back(SourceToJson(src));
    j["outvoted"].push_back(oj);
  }
  j["registrations"] = OrderedJson::array();
  for (const ConsensusRegistration& r : c.registrations) {
    OrderedJson rj;
    rj["block"] = r.block;
    rj["registered"] = r.registered;
    rj["agreement"] = r.agreement;
    rj["of"] = r.of;
    rj["question"] = r.question;
    rj["sources"] = OrderedJson::array();
    for (const auto& s : r.sources)
      rj["sources"].push_back({{"demonstration", s.demonstration}, {"frame", s.frame}});
    j["registrations"].push_back(rj);
  }
  j["questions"] = OrderedJson::array();
  for (const ConsensusQuestion& q : c.questions) {
    OrderedJson qj;
    qj["kind"] = q.kind;
    if (q.step >= 0) qj["step"] = q.step;
    if (q.block >= 0) qj["block"] = q.block;
    qj["readings"] = q.readings;
    qj["votes"] = q.votes;
    qj["why"] = q.why;
    j["questions"].push_back(qj);
  }
  return j.dump(2) + "\n";
}

std::string ConsensusToText(const Consensus& c) {
  std::string text = "# consensus of " + std::to_string(c.demonstrations.size()) + " demonstrations\n";
  for (size_t d = 0; d < c.demonstrations.size(); ++d) {
    const DemonstrationInfo& info = c.demonstrations[d];
    text += "#   " + std::to_string(d + 1) + ": " + info.file + " (" + info.kind + ", " +
            std::to_string(info.steps) + " steps)\n";
  }
  text += "# registered:";
  for (const ConsensusRegistration& r : c.registrations) {
    if (!r.registered) continue;
    text += " " + std::to_string(r.block) + " (" + std::to_string(r.agreement) + " of " +
            std::to_string(r.of) + ")";
  }
  text += c.registered.empty() ? " none\n" : "\n";
  for (const ConsensusRegistration& r : c.registrations) {
    if (!r.registered) {
      text += "#   block " + std::to_string(r.block) + " registered by " + std::to_string(r.agreement) +
              " of " + std::to_string(r.of) + " only: not registered\n";
    }
  }
  auto outvoted_before = [&](size_t step) {
    std::string s;
    for (const OutvotedColumn& o : c.outvoted) {
      if (o.before_step != static_cast<int>(step)) continue;
      s += "      outvoted:";
      for (const ConsensusSource& src : o.sources) {
        s += " " + src.action.ToString() + " (demonstration " + std::to_string(src.demonstration + 1) + ")";
      }
      s += "\n";
    }
    return s;
  };
  for (size_t i = 0; i < c.steps.size(); ++i) {
    text += outvoted_before(i);
    const ConsensusStep& s = c.steps[i];
    char line[160];
    std::snprintf(line, sizeof line, "%3zu  %-20s %d of %d", i + 1, s.action.ToString().c_str(), s.agreement,
                  s.of);
    text += line;
    std::string others;
    for (const ConsensusSource& o : s.others) {
      others += std::string(others.empty() ? "" : ", ") + "demonstration " +
                std::to_string(o.demonstration + 1) + ": " +
                (o.step < 0 ? std::string(kNoStep) : o.action.ToString());
    }
    if (!others.empty()) text += "   (" + others + ")";
    text += "\n";
  }
  text += outvoted_before(c.steps.size());
  for (const ConsensusQuestion& q : c.questions) {
    text += "question (" + q.kind + ")";
    if (q.step >= 0) text += ", step " + std::to_string(q.step + 1);
    if (q.block >= 0) text += ", block " + std::to_string(q.block);
    text += ": " + q.why + "; readings:";
    for (size_t k = 0; k < q.readings.size(); ++k) {
      text += " " + q.readings[k] + (k < q.votes.size() ? " (" + std::to_string(q.votes[k]) + ")" : "");
    }
    text += "\n";
  }
  return text;
}

Status ParseConsensusJson(const std::string& text, const std::string& source, Consensus* out) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(source + ": not valid JSON: " + e.what());
  }
  Reader r(source);
  std::string format;
  if (!j.is_object())
    return Status::Error(source + ": (top level): expected the object `heed consensus --json` writes");
  if (!r.String(j, "format", "", &format)) return r.status();
  if (format != kConsensusFormat) {
    return Status::Error(source + ": format: expected \"" + std::string(kConsensusFormat) + "\", got \"" +
                         format + "\"");
  }
  Consensus c;
  const Json* demos = r.Array(j, "demonstrations", "");
  if (!demos) return r.status();
  for (size_t i = 0; i < demos->size(); ++i) {
    const std::string at = Reader::Index("demonstrations", i);
    DemonstrationInfo d;
    if (!r.String((*demos)[i], "file", at, &d.file) || !r.String((*demos)[i], "kind", at, &d.kind, false) ||
        !r.String((*demos)[i], "source", at, &d.source, false) ||
        !r.Int((*demos)[i], "steps", at, &d.steps, 0)) {
      return r.status();
    }
    c.demonstrations.push_back(d);
  }
  const int n = static_cast<int>(c.demonstrations.size());
  if (n < 2)
    return Status::Error(source + ": demonstrations: expected two or more, got " + std::to_string(n));
  const Json* steps = r.Array(j, "steps", "");
  if (!steps) return r.status();
  for (size_t i = 0; i < steps->size(); ++i) {
    const std::string at = Reader::Index("steps", i);
    const Json& sj = (*steps)[i];
    ConsensusStep s;
    if (!r.Action(sj, "action", at, &s.action) || !r.Int(sj, "of", at, &s.of, n, n) ||
        !r.Int(sj, "agreement", at, &s.agreement, 1, n) ||
        !r.Int(sj, "question", at, &s.question, -1, 1000000000, false) ||
        !ReadSources(sj, "sources", at, n, &r, &s.sources) ||
        !ReadSources(sj, "others", at, n, &r, &s.others)) {
      return r.status();
    }
    c.steps.push_back(s);
  }
  if (const Json* outvoted = r.Array(j, "outvoted", "", false)) {
    for (size_t i = 0; i < outvoted->size(); ++i) {
      const std::string at = Reader::Index("outvoted", i);
      OutvotedColumn o;
      if (!r.Int((*outvoted)[i], "before_step", at, &o.before_step, 0,
                 static_cast<long long>(c.steps.size())) ||
          !ReadSources((*outvoted)[i], "sources", at, n, &r, &o.sources)) {
        return r.status();
      }
      c.outvoted.push_back(o);
    }
  }
  if (!r.ok()) return r.status();
  const Json* registrations = r.Array(j, "registrations", "", false);
  if (!r.ok()) return r.status();
  if (registrations) {
    for (size_t i = 0; i < registrations->size(); ++i) {
      const std::string at = Reader::Index("registrations", i);
      const Json& rj = (*registrations)[i];
      ConsensusRegistration reg;
      if (!r.Int(rj, "block", at, &reg.block, 0) || !r.Int(rj, "of", at, &reg.of, n, n) ||
          !r.Int(rj, "agreement", at, &reg.agreement, 0, n) ||
          !r.Int(rj, "question", at, &reg.question, -1, 1000000000, false)) {
        return r.status();
      }
      const Json* reg_flag = r.Get(rj, "registered", at);
      if (!reg_flag) return r.status();
      if (!reg_flag->is_boolean())
        return Status::Error(source + ": " + at + ".registered: expected true or false");
      reg.registered = reg_flag->get<bool>();
      if (const Json* srcs = r.Array(rj, "sources", at, false)) {
        for (size_t k = 0; k < srcs->size(); ++k) {
          ConsensusRegistration::Source s;
          const std::string sat = Reader::Index(at + ".sources", k);
          if (!r.Int((*srcs)[k], "demonstration", sat, &s.demonstration, 0, n - 1) ||
              !r.Int((*srcs)[k], "frame", sat, &s.frame, -1)) {
            return r.status();
          }
          reg.sources.push_back(s);
        }
      }
      if (!r.ok()) return r.status();
      if (reg.registered) c.registered.push_back(reg.block);
      c.registrations.push_back(reg);
    }
  } else if (const Json* registered = r.Array(j, "registered", "", false)) {
    for (size_t i = 0; i < registered->size(); ++i) {
      const Json& b = (*registered)[i];
      if (!b.is_number_integer() || b.get<long long>() < 0) {
        return Status::Error(source + ": " + Reader::Index("registered", i) + ": expected a block id, got " +
                             b.dump());
      }
      c.registered.push_back(b.get<int>());
    }
  }
  if (!r.ok()) return r.status();
  if (const Json* questions = r.Array(j, "questions", "", false)) {
    for (size_t i = 0; i < questions->size(); ++i) {
      const std::string at = Reader::Index("questions", i);
      const Json& qj = (*questions)[i];
      ConsensusQuestion q;
      if (!r.String(qj, "kind", at, &q.kind) || !r.Int(qj, "step", at, &q.step, -1, 1000000000, false) ||
          !r.Int(qj, "block", at, &q.block, -1, 1000000000, false) ||
          !r.String(qj, "why", at, &q.why, false)) {
        return r.status();
      }
      const Json* readings = r.Array(qj, "readings", at);
      if (!readings) return r.status();
      for (const Json& reading : *readings) {
        if (!reading.is_string()) return Status::Error(source + ": " + at + ".readings: expected strings");
        q.readings.push_back(reading.get<std::string>());
      }
      if (const Json* votes = r.Array(qj, "votes", at, false)) {
        for (const Json& v : *votes) {
          if (!v.is_number_integer()) return Status::Error(source + ": " + at + ".votes: expected integers");
          q.votes.push_back(v.get<int>());
        }
      }
      if (!r.ok()) return r.status();
      c.questions.push_back(q);
    }
  }
  if (!r.ok()) return r.status();
  *out = std::move(c);
  return Status::Ok();
}

}  // namespace heed
