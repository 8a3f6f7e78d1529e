// Benchmarks register themselves here, one file each, and `sweep bench [NAME ...]` runs them.
// A benchmark measures everything it compares within one run (these machines are shared and
// noisy, so only ratios measured side by side mean anything) and returns its figures as JSON.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sweep {

struct BenchOptions {
  int threads = 0;       // 0: all cores
  bool quick = false;    // smaller problem sizes (used by the test suite to check benches run)
  std::string filter;    // bench render: the pixel filter(s) timed against the box ("" or "all": every one)
  std::vector<std::string> cases;  // bench convergence: the camera cases to run (empty: every one)
};

struct BenchInfo {
  std::string name, description;
  std::function<nlohmann::json(const BenchOptions&)> run;
};

std::vector<BenchInfo>& bench_list();

struct BenchRegistration {
  BenchRegistration(std::string name, std::string description, std::function<nlohmann::json(const BenchOptions&)> run) {
    bench_list().push_back({std::move(name), std::move(description), std::move(run)});
  }
};

}  // namespace sweep
