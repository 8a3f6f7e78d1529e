// Running a helper program (the figure and benchmark scripts): an argument vector, no shell, so
// any character in a path is safe.
#pragma once
#include <string>
#include <vector>

namespace sweep {

// Runs argv[0] (a full path) with argv, stdout to `stdout_path` if given, and `fd3` (if ≥ 0) as
// the child's descriptor 3, which it can open as /dev/fd/3: an AtomicOutput's temporary handed
// over without its name. With `stderr_text`, the child's stderr is collected there instead of
// passed through (a script's traceback is not the one-line error a command owes). `stdin_fd` (if
// ≥ 0) is the child's stdin: a file it can reopen from the start as /dev/stdin. Waits for it.
// True if it ran and exited with status 0.
bool run_process(const std::vector<std::string>& argv, const std::string& stdout_path = "", int fd3 = -1,
                 std::string* stderr_text = nullptr, int stdin_fd = -1);

}  // namespace sweep
