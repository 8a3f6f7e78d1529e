#include "renderer/pbrt/report.h"

#include <algorithm>

#include "renderer/error.h"

namespace sweep::pbrt {

const char* status_name(Status s) {
  switch (s) {
    case Status::Translated: return "translated";
    case Status::Approximated: return "approximated";
    default: return "ignored";
  }
}

std::string format_report(const std::vector<ReportRow>& rows) {
  size_t w0 = 8, w1 = 9, w2 = 9;
  for (const auto& r : rows) {
    w0 = std::max(w0, r.loc.str().size());
    w1 = std::max(w1, r.directive.size());
    w2 = std::max(w2, r.param.size());
  }
  auto pad = [](std::string s, size_t w) { return s.size() < w ? s + std::string(w - s.size(), ' ') : s; };
  std::string out = pad("location", w0) + "  " + pad("directive", w1) + "  " + pad("parameter", w2) + "  " +
                    pad("status", 12) + "  how\n";
  int counts[3] = {0, 0, 0};
  for (const auto& r : rows) {
    out += pad(r.loc.str(), w0) + "  " + pad(r.directive, w1) + "  " + pad(r.param.empty() ? "-" : r.param, w2) + "  " +
           pad(status_name(r.status), 12) + "  " + r.how + "\n";
    ++counts[int(r.status)];
  }
  out += std::to_string(rows.size()) + " items: " + std::to_string(counts[0]) + " translated, " +
         std::to_string(counts[1]) + " approximated, " + std::to_string(counts[2]) + " ignored\n";
  return out;
}

void refuse_inexact(const std::vector<ReportRow>& rows) {
  for (const auto& r : rows) {
    if (r.status == Status::Translated) continue;
    std::string what = r.directive + (r.param.empty() ? "" : " \"" + r.param + "\"");
    throw InputError(r.loc.str() + ": " + what + " " + status_name(r.status) + " (" + r.how + "): refused by --strict");
  }
}

Args::Args(const Directive& d, const std::vector<Param>& inherited, std::vector<ReportRow>& rows, std::string title)
    : d_(d), inherited_(inherited), rows_(rows), title_(std::move(title)) {
  for (const Param& p : d.params) entries_.push_back(Entry{&p, false, false, Status::Translated, ""});
  for (const Param& p : inherited_)
    if (!has(p.name)) entries_.push_back(Entry{&p, false, false, Status::Translated, ""});
}

Args::Entry* Args::entry(const std::string& name) {
  for (auto& e : entries_)
    if (e.p->name == name) return &e;
  return nullptr;
}

bool Args::has(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.p->name == name) return true;
  return false;
}

const Param* Args::find(const std::string& name) {
  Entry* e = entry(name);
  if (!e) return nullptr;
  e->used = true;
  return e->p;
}

void Args::fail(const std::string& name, const std::string& message) const {
  for (const auto& e : entries_)
    if (e.p->name == name) fail_at(e.p->loc, "\"" + e.p->type + " " + name + "\": " + message);
  fail_at(d_.loc, title_ + ": " + message);
}

double Args::get_float(const std::string& name, double def) {
  const Param* p = find(name);
  if (!p) return def;
  if (p->type != "float" && p->type != "integer") fail(name, "expected a float");
  if (p->nums.size() != 1) fail(name, "expected one value");
  return p->nums[0];
}

int Args::get_int(const std::string& name, int def) {
  const Param* p = find(name);
  if (!p) return def;
  if (p->type != "integer") fail(name, "expected an integer");
  if (p->nums.size() != 1) fail(name, "expected one value");
  return int(p->nums[0]);
}

bool Args::get_bool(const std::string& name, bool def) {
  const Param* p = find(name);
  if (!p) return def;
  if (p->type != "bool" || p->bools.size() != 1) fail(name, "expected one bool");
  return p->bools[0];
}

std::string Args::get_string(const std::string& name, const std::string& def) {
  const Param* p = find(name);
  if (!p) return def;
  if ((p->type != "string" && p->type != "texture") || p->strs.size() != 1) fail(name, "expected one string");
  return p->strs[0];
}

std::vector<double> Args::get_numbers(const std::string& name) {
  const Param* p = find(name);
  if (!p) return {};
  if (!p->strs.empty() || !p->bools.empty()) fail(name, "expected numbers");
  return p->nums;
}

void Args::note(const std::string& name, Status s, const std::string& how) {
  if (Entry* e = entry(name)) {
    e->used = true;
    if (!e->noted || int(s) > int(e->status)) {
      e->status = s;
      e->how = how;
    }
    e->noted = true;
  }
}

void Args::directive_status(Status s, const std::string& how) {
  if (int(s) >= int(status_)) {
    status_ = s;
    how_ = how;
  }
}

void Args::finish() {
  rows_.push_back({d_.loc, title_, "", status_, how_});
  for (const auto& e : entries_) {
    ReportRow r{e.p->loc, title_, e.p->type + " " + e.p->name, Status::Translated, ""};
    if (e.noted) {
      r.status = e.status;
      r.how = e.how;
    } else if (!e.used) {
      r.status = Status::Ignored;
      r.how = "not used by Sweep's translation";
    }
    rows_.push_back(std::move(r));
  }
}

}  // namespace sweep::pbrt
