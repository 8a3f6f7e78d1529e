// `sweep bench [NAME ...] [--threads K] [--quick] [--filter NAME] [--cases LIST] [--json]`: runs registered benchmarks.
#include <iostream>

#include "bench/bench.h"
#include "cli/command.h"
#include "renderer/error.h"

namespace sweep {
namespace {

struct Opts {
  std::vector<std::string> names;
  BenchOptions bench;
  bool list = false;
};

CommandRegistration reg("bench", "Run benchmarks (speed ratios measured in one run)", [](CLI::App& app) {
  auto o = std::make_shared<Opts>();
  app.add_option("names", o->names, "Benchmarks to run (default: all)");
  app.add_option("--threads", o->bench.threads, "Worker threads (0: all cores)")->check(in_range(0, kMaxThreads));
  app.add_flag("--quick", o->bench.quick, "Small problem sizes, for a smoke test");
  app.add_option("--filter", o->bench.filter,
                 "bench render: pixel filter to time against the box filter (tent, gaussian, gaussian_pbrt, mitchell, "
                 "lanczos; default all)")
      ->check(CLI::IsMember(std::vector<std::string>{"all", "box", "tent", "gaussian", "gaussian_pbrt", "mitchell", "lanczos"}));
  app.add_option("--cases", o->bench.cases,
                 "bench convergence: camera cases to run, comma-separated (bowl, disc, bowl_unaimed, disc_unaimed, "
                 "thin_lens; default all)")
      ->delimiter(',');
  app.add_flag("--list", o->list, "List the benchmarks and exit");
  return [o]() {
    auto& list = bench_list();
    if (o->list) {
      for (auto& b : list) std::cout << b.name << "\t" << b.description << "\n";
      return kExitOk;
    }
    for (auto& n : o->names) {
      bool found = false;
      for (auto& b : list) found |= b.name == n;
      if (!found) throw InputError("unknown benchmark \"" + n + "\" (sweep bench --list)");
    }
    nlohmann::json all = nlohmann::json::object();
    for (auto& b : list) {
      if (!o->names.empty() && std::find(o->names.begin(), o->names.end(), b.name) == o->names.end()) continue;
      std::cerr << "bench " << b.name << ": " << b.description << "\n";
      all[b.name] = b.run(o->bench);
      std::cout << nlohmann::json{{b.name, all[b.name]}}.dump(2) << std::endl;
    }
    return kExitOk;
  };
});

}  // namespace
}  // namespace sweep
