// `sweep dataset` (study/dataset.h, docs/dataset.md) on a tiny spec: the fish scene on a 96² film
// (same pixel pitch) with the yellow fish at a random depth, speed, direction and place inside it,
// a random bokeh and noise, 8 spp, 6 items. The promises: every item a pure function of (spec,
// id) whatever the shard count, worker count, duplicate workers or a kill -9; the manifest's
// checksums verify; a bad spec fails at plan with one line.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "study/dataset.h"
#include "tests/support/scenes.h"

using namespace sweep;
namespace fs = std::filesystem;

namespace {

std::string write_spec(const std::string& dir, int items = 6) {
  json spec = {
      {"scene", std::string(SWEEP_SOURCE_DIR) + "/scenes/fish/fish.json"},
      {"set", {"film.resolution=[96,96]", "camera.sensor_width=0.00096"}},
      {"items", items},
      {"root_seed", 7},
      {"spp", 8},
      {"bokeh", {{"choice", {"disc", "bowl", "clipped_bowl"}}}},
      {"objects", {{"yellow_fish", {{"s", {{"uniform", {-0.3, 0.3}}}}, {"speed", {{"uniform", {0, 40}}}},
                                    {"direction_deg", {{"uniform", {0, 360}}}},
                                    {"raster", {{{"uniform", {40, 56}}}, {{"uniform", {40, 56}}}}}}}}},
      {"noise", {{"gaussian_sigma", {{"log_uniform", {5e-4, 4e-3}}}}, {"poisson_photons", {{"choice", {nullptr, 1000}}}}}},
      {"strict_placement", true}};
  const std::string path = dir + "/spec.json";
  std::ofstream(path) << spec.dump(2);
  return path;
}

std::string sweep_cmd(const std::string& args) { return std::string(SWEEP_BINARY) + " " + args; }

int run(const std::string& args) {
  int st = std::system((sweep_cmd(args) + " > /dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// id -> files (name -> xxh64) from every shard's manifest: the "manifest contents" that must agree.
std::map<int64_t, json> manifest_files(const std::string& ds) {
  std::map<int64_t, json> out;
  if (!fs::exists(ds + "/manifest")) return out;  // a run that failed before making it
  for (auto& e : fs::directory_iterator(ds + "/manifest")) {
    std::ifstream f(e.path());
    for (std::string line; std::getline(f, line);)
      if (!line.empty()) {
        json j = json::parse(line);
        REQUIRE(out.count(j["id"].get<int64_t>()) == 0);  // each item listed once
        out[j["id"].get<int64_t>()] = {{"seed", j["seed"]}, {"files", j["files"]}};
      }
  }
  return out;
}

bool no_temporaries(const std::string& ds) {
  if (!fs::exists(ds + "/items")) return true;  // a run that failed before making it (at the lowest memory limits)
  for (auto& e : fs::directory_iterator(ds + "/items"))
    if (e.path().filename().string().rfind(".tmp-", 0) == 0) return false;
  return true;
}

}  // namespace

TEST_CASE("dataset: items are the same bytes for 1 shard, 4 shards, 4 shards on 2 workers and after kill -9", "[dataset][slow_sanitized]") {
  const std::string dir = test::temp_dir("dataset_same");
  const std::string spec = write_spec(dir);
  REQUIRE(run("dataset plan " + spec + " -o " + dir + "/one") == 0);
  REQUIRE(run("dataset plan " + spec + " -o " + dir + "/four --shards 4") == 0);
  REQUIRE(run("dataset plan " + spec + " -o " + dir + "/workers --shards 4") == 0);
  REQUIRE(run("dataset plan " + spec + " -o " + dir + "/killed --shards 4") == 0);
  // The plan does not depend on the shard count: the same overrides and seeds per id.
  {
    std::ifstream a(dir + "/one/plan.jsonl"), b(dir + "/four/plan.jsonl");
    std::string la, lb;
    int n = 0;
    while (std::getline(a, la) && std::getline(b, lb)) {
      json ja = json::parse(la), jb = json::parse(lb);
      CHECK(ja["overrides"] == jb["overrides"]);
      CHECK(ja["seed"] == jb["seed"]);
      CHECK(ja["seed"].get<uint64_t>() == study::item_seed(7, uint64_t(n)));
      CHECK(jb["shard"].get<int>() == n % 4);
      ++n;
    }
    CHECK(n == 6);
  }
  REQUIRE(run("dataset render " + dir + "/one --quiet --threads 2") == 0);
  for (int k = 0; k < 4; ++k) REQUIRE(run("dataset render " + dir + "/four --quiet --shard " + std::to_string(k)) == 0);
  for (int k = 0; k < 4; ++k) REQUIRE(run("dataset render " + dir + "/workers --quiet --workers 2 --threads 2 --shard " + std::to_string(k)) == 0);

  // kill -9 once the first item of shard 0 is in place, then render everything again.
  pid_t pid = fork();
  if (pid == 0) {
    execl(SWEEP_BINARY, SWEEP_BINARY, "dataset", "render", (dir + "/killed").c_str(), "--shard", "0", "--quiet", "--threads", "1",
          (char*)nullptr);
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(dir + "/killed/items/000000") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status));  // killed mid-shard, not finished
  for (int k = 0; k < 4; ++k) REQUIRE(run("dataset render " + dir + "/killed --quiet --shard " + std::to_string(k)) == 0);

  auto one = manifest_files(dir + "/one");
  REQUIRE(one.size() == 6);
  CHECK(manifest_files(dir + "/four") == one);
  CHECK(manifest_files(dir + "/workers") == one);
  CHECK(manifest_files(dir + "/killed") == one);
  for (const char* ds : {"one", "four", "workers", "killed"}) {
    INFO(ds);
    CHECK(no_temporaries(dir + "/" + ds));
    CHECK(run("dataset verify " + dir + "/" + ds) == 0);
  }
}

TEST_CASE("dataset: a lost manifest line is adopted, duplicate workers never corrupt, verify catches a changed byte", "[dataset][slow_sanitized]") {
  const std::string dir = test::temp_dir("dataset_faults");
  const std::string spec = write_spec(dir, 4);
  const std::string ds = dir + "/ds";
  REQUIRE(run("dataset plan " + spec + " -o " + ds + " --shards 1") == 0);
  // Two workers on the same shard at once, by mistake.
  std::string both = sweep_cmd("dataset render " + ds + " --quiet --threads 1") + " & " + sweep_cmd("dataset render " + ds + " --quiet --threads 1") +
                     " & wait";
  REQUIRE(std::system(both.c_str()) == 0);
  auto good = manifest_files(ds);  // REQUIREs every id once
  CHECK(good.size() == 4);
  CHECK(no_temporaries(ds));
  CHECK(run("dataset verify " + ds) == 0);

  // A crash between the rename and the manifest append: the folder is complete, its line lost.
  {
    std::ifstream f(ds + "/manifest/shard-0.jsonl");
    std::vector<std::string> lines;
    for (std::string l; std::getline(f, l);) lines.push_back(l);
    f.close();
    std::ofstream o(ds + "/manifest/shard-0.jsonl", std::ios::trunc);
    for (size_t i = 0; i + 1 < lines.size(); ++i) o << lines[i] << "\n";
  }
  // A temporary of a process that is gone (kill -9 mid-item; the pid is a child that has exited),
  // and one of another host, which this host cannot judge and leaves alone.
  pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::string stale = ds + "/items/.tmp-000003-" + std::string(host) + "-" + std::to_string(dead) + "-1";  // "-1": the worker index, not a pid
  const std::string foreign = ds + "/items/.tmp-000003-other-host-1-0";
  fs::create_directories(stale);
  fs::create_directories(foreign);
  auto st = test::run_sweep("dataset status " + ds);
  CHECK(st.out.find("3 of 4 items done") != std::string::npos);
  CHECK(st.out.find("--array=0") != std::string::npos);
  auto r = test::run_sweep("dataset render " + ds + " --threads 1");
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("0 rendered, 3 already done, 1 adopted") != std::string::npos);
  CHECK(manifest_files(ds) == good);
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(foreign));
  fs::remove_all(foreign);

  // One flipped byte in one file: verify names it and exits 1; status (sizes only) still passes it.
  const std::string victim = ds + "/items/000002/sharp.exr";
  {
    std::fstream f(victim, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-100, std::ios::end);
    char c = 0;
    f.get(c);
    f.seekp(-100, std::ios::end);
    f.put(char(c ^ 0x5a));
  }
  auto v = test::run_sweep("dataset verify " + ds);
  CHECK(v.exit_code == 1);
  CHECK(v.err.find("000002/sharp.exr: checksum") != std::string::npos);
  fs::resize_file(victim, 10);
  auto s2 = test::run_sweep("dataset status " + ds);
  CHECK(s2.out.find("3 of 4 items done") != std::string::npos);  // now corrupt by size
}

TEST_CASE("dataset: an item that runs out of memory fails in one line and leaves no temporary folder", "[dataset]") {
  // Address-space limits around where the fish scene's render fits (its PNG textures load the
  // OpenImageIO module, ~0.9 GiB in all): a run that fails part-way through an item, after some of
  // its files are written, once left its .tmp- folder for the next run on the same host to find.
  if (test::kAddressSanitizer) {
    WARN("skipped: AddressSanitizer needs terabytes of address space");
    return;
  }
  const std::string dir = test::temp_dir("dataset_lowmem");
  const std::string spec = write_spec(dir, 1);
  REQUIRE(run("dataset plan " + spec + " -o " + dir + "/plan") == 0);
  int failed = 0, succeeded = 0;
  for (int mib = 768; mib <= 1280; mib += 32) {
    const std::string ds = dir + "/ds" + std::to_string(mib);
    fs::copy(dir + "/plan", ds, fs::copy_options::recursive);
    auto r = test::run_sweep("dataset render " + ds + " --quiet --threads 2", "timeout -s KILL 120 prlimit --as=" + std::to_string(size_t(mib) << 20) + " -- ");
    INFO(mib << " MiB: exit " << r.exit_code << ", stderr: " << r.err);
    CHECK(no_temporaries(ds));
    if (r.exit_code == 0) {
      ++succeeded;
      CHECK(run("dataset verify " + ds) == 0);
      break;  // every larger limit succeeds too
    }
    ++failed;
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("not enough memory") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(manifest_files(ds).empty());
  }
  CHECK(failed > 0);
  CHECK(succeeded > 0);
}

TEST_CASE("dataset: SIGTERM (scancel) part-way through an item removes its temporary folder, finished items stay", "[dataset]") {
  const std::string dir = test::temp_dir("dataset_sigterm");
  const std::string spec = write_spec(dir, 2);
  const std::string ds = dir + "/ds";
  REQUIRE(run("dataset plan " + spec + " -o " + ds) == 0);
  pid_t pid = fork();
  if (pid == 0) {
    int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, STDERR_FILENO);
    execl(SWEEP_BINARY, SWEEP_BINARY, "dataset", "render", ds.c_str(), "--quiet", "--threads", "1", (char*)nullptr);
    _exit(127);
  }
  // Wait until an item's temporary folder holds a finished file (its blurred image, written first).
  // Up to 5 minutes: under the sanitizers on a loaded 2-core host the first file took over 60 s.
  auto temporary_with_a_file = [&] {
    std::error_code ec;
    for (auto& e : fs::directory_iterator(ds + "/items", ec))
      if (e.path().filename().string().rfind(".tmp-", 0) == 0 && !fs::is_empty(e.path(), ec)) return true;
    return false;
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (!temporary_with_a_file() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(300))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const bool started = temporary_with_a_file();
  if (!started) {  // do not leave the renderer running
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
  REQUIRE(started);
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
  CHECK(no_temporaries(ds));
  const size_t finished = manifest_files(ds).size();
  CHECK(finished < 2);
  REQUIRE(run("dataset render " + ds + " --quiet --threads 2") == 0);
  CHECK(manifest_files(ds).size() == 2);
  CHECK(run("dataset verify " + ds) == 0);
}

TEST_CASE("dataset: a full disk mid-item exits 2 in one line naming the item's file, leaving no temporary folder", "[dataset]") {
  // A 400 kB tmpfs in a private mount namespace (root and unshare -m, as tests/renderer/
  // test_full_disk.cpp): one item of the tiny spec is ~340 kB, so with 150 kB of filler its first
  // EXRs fit and a later one does not.
  if (geteuid() != 0 || std::system("unshare -m true > /dev/null 2>&1") != 0) {
    WARN("needs root and unshare -m to mount a small tmpfs; skipped");
    return;
  }
  const std::string dir = test::temp_dir("dataset_full_disk"), mnt = dir + "/disk";
  const std::string spec = write_spec(dir, 1);
  REQUIRE(run("dataset plan " + spec + " -o " + dir + "/plan") == 0);
  fs::create_directories(mnt);
  std::ofstream(dir + "/run.sh") << "set -u\n"
      "mount -t tmpfs -o size=400k sweep-full '" << mnt << "' || exit 90\n"
      "cp -a '" << dir << "/plan' '" << mnt << "/ds'\n"
      "head -c 153600 /dev/zero > '" << mnt << "/filler'\n"
      << sweep_cmd("dataset render '" + mnt + "/ds' --quiet --threads 2") << " 2> '" << dir << "/err'; echo $? > '" << dir << "/rc'\n"
      "ls -A '" << mnt << "/ds/items' > '" << dir << "/ls'\n"
      "cat '" << mnt << "'/ds/manifest/* > '" << dir << "/manifest' 2> /dev/null\n"
      "exit 0\n";
  int st = std::system(("unshare -m sh '" + dir + "/run.sh' > '" + dir + "/log' 2>&1").c_str());
  REQUIRE(WIFEXITED(st));
  REQUIRE(WEXITSTATUS(st) == 0);
  auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string err = slurp(dir + "/err");
  INFO(err);
  CHECK(slurp(dir + "/rc") == "2\n");
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK(err.find("No space left on device") != std::string::npos);
  CHECK(err.find(mnt + "/ds/items/000000/") != std::string::npos);  // the item's file, not the temporary's
  CHECK(err.find(".tmp-") == std::string::npos);
  CHECK(slurp(dir + "/ls").empty());
  CHECK(slurp(dir + "/manifest").empty());
}

TEST_CASE("dataset: labels, PSFs and exact ids of an item", "[dataset][slow_sanitized]") {
  const std::string dir = test::temp_dir("dataset_item");
  const std::string spec = write_spec(dir, 1);
  const std::string ds = dir + "/ds";
  REQUIRE(run("dataset plan " + spec + " -o " + ds) == 0);
  REQUIRE(run("dataset render " + ds + " --quiet") == 0);
  const std::string item = ds + "/items/000000";
  Image psf = read_image(item + "/psf.exr");
  CHECK(psf.width == 257);
  for (const char* ch : {"centre.Y", "floor.Y", "yellow_fish.Y", "blue_fish.Y", "red_fish.Y"}) {
    INFO(ch);
    int c = psf.channel_index(ch);
    REQUIRE(c >= 0);
    double sum = 0;
    for (float v : psf.plane(c)) sum += v;
    CHECK(sum == Approx(1).margin(0.01));  // unit sum; what the 257² grid does not hold is lost
  }
  // The blurred image names its item in its header (docs/dataset.md's layout).
  Image blurred = read_image(item + "/blurred.exr");
  REQUIRE(blurred.metadata.count("sweep:dataset.item") == 1);
  CHECK(blurred.metadata["sweep:dataset.item"].get<double>() == 0);
  Image sharp = read_image(item + "/sharp.exr");
  const int id = sharp.channel_index("objectId");
  REQUIRE(id >= 0);
  std::set<float> ids;
  for (float v : sharp.plane(id)) ids.insert(v);
  for (float v : ids) CHECK(v == std::floor(v));  // exact ids, not averages
  CHECK(ids.count(1.f));  // the yellow fish is in view
  std::ifstream lf(item + "/labels.json");
  json labels = json::parse(lf);
  json fish = labels["objects"][1];
  CHECK(fish["name"] == "yellow_fish");
  CHECK(std::abs(fish["s"].get<double>()) <= 0.3 + 1e-6);
  CHECK(std::hypot(fish["m"][0].get<double>(), fish["m"][1].get<double>()) <= 40 + 1e-3);
  CHECK(fish["bbox"].is_array());
  CHECK(labels["dictionary"]["A"].get<double>() == Approx(100).epsilon(1e-4));
  // The Python reader opens the real thing (python/tests, SWEEP_TEST_DATASET).
  std::string py = "cd '" + std::string(SWEEP_SOURCE_DIR) + "' && SWEEP_TEST_DATASET='" + ds +
                   "' /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests -k real > '" + dir + "/py.log' 2>&1";
  int pst = std::system(py.c_str());
  std::ifstream pl(dir + "/py.log");
  std::stringstream ps;
  ps << pl.rdbuf();
  INFO(ps.str());
  CHECK(WEXITSTATUS(pst) == 0);
  CHECK(ps.str().find("1 passed") != std::string::npos);
}

TEST_CASE("dataset: a bad spec fails at plan with one line and writes nothing", "[dataset]") {
  const std::string dir = test::temp_dir("dataset_bad");
  const std::string spec = write_spec(dir);
  struct Case {
    std::string set, expect;
  } cases[] = {
      {"--set colour=blue", "colour"},
      {"--set 'objects.yellow_fish.s={\"uniform\":[0.4,0.1]}'", "empty range"},
      {"--set 'objects.yellow_fish.s={\"uniform\":[0,0.7]}'", "outside the sweep"},
      {"--set 'objects.yellow_fish.speed={\"uniform\":[0,80]}'", "outside M/2"},
      {"--set 'objects.shark={\"s\":0}'", "no object named \"shark\""},
      {"--set items=0", "items"},
      // Item 0 draws "disc" with this seed; the validation's items at every choice reach the second.
      {"--set 'bokeh={\"choice\":[\"disc\",\"fisheye\"]}' --set root_seed=1", "fisheye"},
      // Values that would only fail when drawn or rendered (as internal errors, exit 1) before.
      {"--set objects.yellow_fish.speed=fast", "objects.yellow_fish.speed: expected a number"},
      {"--set 'objects.yellow_fish.direction_deg=[1,2]'", "objects.yellow_fish.direction_deg: expected a number"},
      {"--set 'noise.gaussian_sigma={\"choice\":[0.001,\"a\"]}'", "noise.gaussian_sigma.choice[1]: expected a number"},
      {"--set 'noise.poisson_photons={\"a\":1,\"b\":2}'", "noise.poisson_photons: expected a number or null"},
      {"--set 'objects.yellow_fish.s={\"uniform\":[-1e308,1e308]}'", "range too wide"},
      // 2^53 + 1: a double would round it to 2^53 and record a seed the spec does not hold.
      {"--set root_seed=9007199254740993", "root_seed: expected an integer from 0 to 2^53"},
  };
  for (const Case& c : cases) {
    const std::string out = dir + "/out";
    auto r = test::run_sweep_bounded("dataset plan " + spec + " -o " + out + " " + c.set);
    INFO(c.set << " -> " << r.err);
    CHECK_FALSE(r.timed_out);  // a bad input fails fast, under kHostileMiB of address space
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
  // A plan that fails while writing (here a 100-byte file-size limit) into folders it had to create
  // removes all of them, not only the innermost (a/b/c used to leave a/b behind).
  auto r = test::run_sweep("dataset plan " + spec + " -o " + dir + "/a/b/c", "prlimit --fsize=100 -- ");
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(dir + "/a"));
}

TEST_CASE("dataset: the Slurm script is a throttled, requeueable job array over the shards", "[dataset]") {
  const std::string dir = test::temp_dir("dataset_slurm");
  const std::string spec = write_spec(dir);
  const std::string ds = dir + "/ds";
  REQUIRE(run("dataset plan " + spec + " -o " + ds + " --shards 4") == 0);
  auto r = test::run_sweep("dataset slurm " + ds + " --parallel 2 --time 00:10:00 --partition debug");
  REQUIRE(r.exit_code == 0);
  std::ifstream f(ds + "/slurm/render.sbatch");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  CHECK(s.find("#SBATCH --array=0-3%2") != std::string::npos);
  CHECK(s.find("#SBATCH --requeue") != std::string::npos);
  CHECK(s.find("/slurm/logs/%A_%a.out") != std::string::npos);
  CHECK(s.find("#SBATCH --time=00:10:00") != std::string::npos);
  CHECK(s.find("#SBATCH --partition=debug") != std::string::npos);
  CHECK(s.find("dataset render") != std::string::npos);
  CHECK(test::run_sweep("dataset slurm " + ds + " --time 'x;rm'").exit_code == 2);
}

TEST_CASE("dataset: an edited plan or manifest is a one-line error or a reported problem, never a crash or an internal error", "[dataset]") {
  const std::string dir = test::temp_dir("dataset_tampered");
  const std::string spec = write_spec(dir, 2);
  const std::string ds = dir + "/ds";
  REQUIRE(run("dataset plan " + spec + " -o " + ds + " --shards 2") == 0);
  std::ifstream in(ds + "/plan.jsonl");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  REQUIRE(lines.size() == 2);
  auto write_plan = [&](const std::string& first) {
    std::ofstream(ds + "/plan.jsonl") << first << "\n" << lines[1] << "\n";
  };
  auto edited = [&](const std::string& key, const json& value) {
    json j = json::parse(lines[0]);
    j[key] = value;
    return j.dump();
  };
  struct Case {
    std::string first_line, expect;
  } cases[] = {
      {edited("shard", 99999), "plan.jsonl: line 1: shard: 99999 is out of range (at most 1)"},  // indexed past the shards: a segfault
      {edited("shard", -7), "plan.jsonl: line 1: shard: expected a whole number"},
      {edited("id", "zero"), "plan.jsonl: line 1: id: expected a whole number"},
      {edited("id", 1), "plan.jsonl: line 2: id: item 1 is planned twice"},
      {edited("noise", {{"gaussian_sigma", "abc"}}), "plan.jsonl: line 1: noise: expected"},
      {edited("overrides", {1, 2}), "plan.jsonl: line 1: overrides: expected an array of strings"},
      {"[1, 2]", "plan.jsonl: line 1: id: missing"},
  };
  for (const Case& c : cases) {
    write_plan(c.first_line);
    // Every command reads the plan through open_dataset_dir, which loads the spec's scenes (seconds):
    // all three on the crash that was, verify on the rest.
    std::vector<const char*> cmds = {"verify"};
    if (&c == &cases[0]) cmds = {"status", "verify", "render"};
    for (const char* cmd : cmds) {
      auto r = test::run_sweep_bounded(std::string("dataset ") + cmd + " " + ds + (std::string(cmd) == "render" ? " --quiet" : ""));
      INFO(cmd << " with line 1 = " << c.first_line << " -> exit " << r.exit_code << ": " << r.err);
      CHECK(r.exit_code == 2);
      CHECK(r.err.find(c.expect) != std::string::npos);
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    }
  }
  write_plan(lines[0]);
  // A manifest line that is JSON but not a record (a file name that climbs out of the item, bytes
  // that are not a number) is not trusted: nothing outside the item is hashed, and verify says so.
  fs::create_directories(ds + "/manifest");
  std::ofstream(ds + "/manifest/shard-0.jsonl")
      << R"({"id": 0, "files": {"../../../../etc/hostname": {"bytes": 1, "xxh64": "0000000000000000"}}})" << "\n"
      << R"({"id": 1, "files": {}})" << "\n";  // naming no file: it would have counted as done
  auto r = test::run_sweep("dataset verify " + ds);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("manifest/shard-0.jsonl: line 1: not a manifest record") != std::string::npos);
  CHECK(r.err.find("manifest/shard-0.jsonl: line 2: not a manifest record") != std::string::npos);
  CHECK((r.out + r.err).find("hostname") == std::string::npos);
  r = test::run_sweep("dataset status " + ds);
  CHECK(r.exit_code == 0);
  // A file where the items folder belongs: one line, exit 2 (it was an internal error).
  fs::remove_all(ds + "/items");
  std::ofstream(ds + "/items") << "not a folder";
  r = test::run_sweep_bounded("dataset render " + ds + " --quiet");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("items: cannot create the folder") != std::string::npos);
}
