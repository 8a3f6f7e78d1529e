// What `sweep import --report` prints: one row per directive and per parameter the importer met,
// each translated, approximated (and how) or ignored (and why). `--strict` refuses the first row
// that is not translated, naming it by file:line:col.
#pragma once
#include <string>
#include <vector>

#include "renderer/pbrt/parser.h"

namespace sweep::pbrt {

enum class Status { Translated, Approximated, Ignored };

struct ReportRow {
  Loc loc;
  std::string directive;  // "Shape \"sphere\""
  std::string param;      // "" for the directive itself, else "float radius"
  Status status = Status::Translated;
  std::string how;
};

const char* status_name(Status s);
// A fixed-width table (location, directive, parameter, status, how), one row a line.
std::string format_report(const std::vector<ReportRow>& rows);
// Throws InputError at the first row that is not translated.
void refuse_inexact(const std::vector<ReportRow>& rows);

// The parameters of one directive (its own, then those an Attribute gave its category), with
// what became of each. Lookups mark a parameter used; finish() reports every parameter: used ones
// translated unless noted otherwise, unused ones ignored.
class Args {
 public:
  Args(const Directive& d, const std::vector<Param>& inherited, std::vector<ReportRow>& rows, std::string title);
  const Directive& directive() const { return d_; }
  const Param* find(const std::string& name);           // marks it used
  bool has(const std::string& name) const;
  double get_float(const std::string& name, double def);
  int get_int(const std::string& name, int def);
  bool get_bool(const std::string& name, bool def);
  std::string get_string(const std::string& name, const std::string& def);
  // All numbers of a parameter (point3 P, integer indices); empty if absent.
  std::vector<double> get_numbers(const std::string& name);
  void note(const std::string& name, Status s, const std::string& how);  // for a parameter
  void directive_status(Status s, const std::string& how);               // for the directive
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;
  void finish();

 private:
  struct Entry {
    const Param* p;
    bool used = false;
    bool noted = false;
    Status status = Status::Translated;
    std::string how;
  };
  Entry* entry(const std::string& name);
  const Directive& d_;
  const std::vector<Param> inherited_;  // a copy: entries_ point into it
  std::vector<Entry> entries_;
  std::vector<ReportRow>& rows_;
  std::string title_;
  Status status_ = Status::Translated;
  std::string how_;
};

}  // namespace sweep::pbrt
