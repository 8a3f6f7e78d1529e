// Running a helper program (the figure and benchmark scripts): an argument vector, no shell, so
// any character in a path is safe.
#pragma once
#include <string>
#include <vector>

namespace sweep {

// Runs argv[0] (a full path) with argv, stdout to `stdout_path` if given; waits for it. True if it
// ran and exited with status 0.
bool run_process(const std::vector<std::string>& argv, const std::string& stdout_path = "");

}  // namespace sweep
