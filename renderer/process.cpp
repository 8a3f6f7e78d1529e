#include "renderer/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

namespace sweep {

bool run_process(const std::vector<std::string>& args, const std::string& stdout_path, int fd3, std::string* stderr_text, int stdin_fd) {
  std::vector<std::string> copy = args;  // posix_spawn takes char*, not const char*
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!stdout_path.empty())
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // stdin first: stdin_fd may itself be 3, which the next action replaces.
  if (stdin_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdin_fd, STDIN_FILENO);
  // dup2 onto 3 clears close-on-exec, except when the descriptor already is 3 (a no-op before
  // glibc 2.29): then a copy above it is what is duplicated.
  int copy_fd = -1;
  if (fd3 == 3) copy_fd = fcntl(fd3, F_DUPFD_CLOEXEC, 10);
  if (fd3 >= 0) posix_spawn_file_actions_adddup2(&actions, copy_fd >= 0 ? copy_fd : fd3, 3);
  int err_pipe[2] = {-1, -1};
  if (stderr_text && ::pipe2(err_pipe, O_CLOEXEC) == 0) posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  pid_t pid;
  int status = 0;
  const bool spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0;
  if (err_pipe[1] >= 0) ::close(err_pipe[1]);
  if (err_pipe[0] >= 0) {  // read to EOF before waiting: a full pipe would block the child
    char buf[4096];
    for (ssize_t n; spawned && ((n = ::read(err_pipe[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR));)
      if (n > 0 && stderr_text->size() < (1u << 20)) stderr_text->append(buf, size_t(n));
    ::close(err_pipe[0]);
  }
  bool ok = spawned && waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  posix_spawn_file_actions_destroy(&actions);
  if (copy_fd >= 0) close(copy_fd);
  return ok;
}

}  // namespace sweep
