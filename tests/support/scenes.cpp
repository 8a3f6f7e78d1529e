#include "tests/support/scenes.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sweep::test {

std::unique_ptr<Scene> scene_from(const json& j) { return load_scene_json(j, "test.json"); }

Image render_scene(const Scene& s, int spp, int threads, uint64_t seed) {
  RenderOptions o;
  o.spp = spp;
  o.threads = threads;
  o.seed = seed;
  return render(s, o).image;
}

static std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string temp_dir(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path p = fs::temp_directory_path() / ("sweep_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

static CliResult run_command(const std::string& prefix, const std::string& args) {
  static int counter = 0;
  std::string base = temp_dir("cli") + "/run" + std::to_string(counter++);
  std::string cmd = prefix + std::string(SWEEP_BINARY) + " " + args + " > " + base + ".out 2> " + base + ".err < /dev/null";
  auto t0 = std::chrono::steady_clock::now();
  int status = std::system(cmd.c_str());
  CliResult r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

CliResult run_sweep(const std::string& args, const std::string& prefix) { return run_command(prefix, args); }

CliResult run_sweep_bounded(const std::string& args) {
  // timeout(1) exits 137 when its SIGKILL ends the command; prlimit(1) sets RLIMIT_AS for it.
  std::string prefix = "timeout -s KILL " + std::to_string(kHostileSeconds) + " ";
  if (!kAddressSanitizer) prefix += "prlimit --as=" + std::to_string(size_t(kHostileMiB) << 20) + " -- ";
  CliResult r = run_command(prefix, args);
  r.timed_out = r.exit_code == 137 && r.seconds >= kHostileSeconds - 1;
  return r;
}

}  // namespace sweep::test
