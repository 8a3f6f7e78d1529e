// `sweep mtf` as a command: the --table1 --json contract, bad input (one line, exit 2), and --plot
// (the PNG through the temporary's descriptor; a full disk is one line).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace {
struct Run {
  int code;
  std::string out, err;
};
Run run_sweep(const std::string& args) {
  auto base = std::filesystem::temp_directory_path() / ("sweep_mtf_cli_" + std::to_string(::getpid()));
  std::string out = base.string() + ".out", err = base.string() + ".err";
  int status = std::system((std::string(SWEEP_BINARY) + " " + args + " > " + out + " 2> " + err).c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}
}  // namespace

TEST_CASE("sweep mtf --table1 --json has the issue's keys", "[mtf][cli][table1]") {
  auto r = run_sweep("mtf --table1 --json");
  INFO(r.err);
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  for (const char* name : {"disc", "bowl"}) {
    INFO(name);
    REQUIRE(j.contains(name));
    auto& b = j[name];
    CHECK(b["theory"]["hf_preservation_percent"].is_number());
    CHECK(b["theory"]["invariance_percent"].is_number());
    REQUIRE(b["measured"].size() == 3);
    std::vector<double> rhos;
    for (auto& m : b["measured"]) {
      rhos.push_back(m["rho"].get<double>());
      CHECK(m["hf_preservation_percent"].get<double>() > 0);
      CHECK(m["invariance_percent"].get<double>() <= 100);
    }
    CHECK(rhos == std::vector<double>{0.5, 0.75, 1.0});
  }
  CHECK(j["disc"]["M"].get<double>() == Approx(100 / std::sqrt(3.0)));
  CHECK(j["bowl"]["M"].get<double>() == Approx(100));
}

TEST_CASE("sweep mtf: bad input is one line and exit 2", "[mtf][cli]") {
  auto out = std::filesystem::temp_directory_path() / ("sweep_mtf_bad_" + std::to_string(::getpid()) + ".json");
  for (const char* bad : {"--f nan", "--f -0.1", "--bokeh sphere", "--rho 1.5", "--T 0", "--n-s 1", "--w 0",
                          "--bokeh clipped_bowl:abc"}) {
    auto r = run_sweep(std::string("mtf ") + bad + " -o " + out.string());
    INFO(bad << ": " << r.err);
    CHECK(r.code == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(!std::filesystem::exists(out));
  }
}

TEST_CASE("sweep mtf --plot: the PNG is drawn through the temporary's descriptor and renamed into place", "[mtf][cli]") {
  // The plot script gets the temporary as /dev/fd/3 (not its name): the PNG must arrive whole,
  // for the curves and for --table1, and nothing else may be left in the folder.
  auto dir = std::filesystem::temp_directory_path() / ("sweep_mtf_plot_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* mode : {"--bokeh bowl --n-s 3 --n-m 5", "--table1"}) {
    const auto png = dir / "plot.png";
    auto r = run_sweep(std::string("mtf ") + mode + " --plot " + png.string());
    INFO(mode << ": " << r.err);
    REQUIRE(r.code == 0);
    std::ifstream f(png, std::ios::binary);
    std::string head(8, '\0');
    f.read(head.data(), 8);
    CHECK(head == "\x89PNG\r\n\x1a\n");
    CHECK(std::filesystem::file_size(png) > 10000);  // a drawn figure, not an empty file
    CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 1);
    std::filesystem::remove(png);
  }
  // SIGTERM while the script draws: the PNG and the script's JSON input (a temporary beside it,
  // given as its stdin; it used to be /tmp/sweep_mtf_PID.json, left behind) are both removed.
  const std::string cmd = std::string(SWEEP_BINARY) + " mtf --bokeh bowl --plot '" + (dir / "sig.png").string() + "' > /dev/null 2>&1 & p=$!; sleep 0.2; kill -TERM $p; wait $p; echo $?";
  FILE* f = popen(cmd.c_str(), "r");
  REQUIRE(f);
  char rc[16] = {};
  REQUIRE(fgets(rc, sizeof rc, f));
  pclose(f);
  INFO("exit " << rc);
  CHECK(std::string(rc) == "143\n");
  CHECK(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST_CASE("sweep mtf --plot on a full disk: one line, exit 2, nothing left", "[mtf][cli][output]") {
  // The plot script's traceback used to reach stderr, and the command then said "internal error"
  // (exit 1). A 40 KiB tmpfs in a private mount namespace (needs root and unshare -m) holds no
  // figure (~60 KB).
  if (geteuid() != 0 || std::system("unshare -m true > /dev/null 2>&1") != 0) {
    WARN("needs root and unshare -m to mount a small tmpfs; skipped");
    return;
  }
  auto dir = std::filesystem::temp_directory_path() / ("sweep_mtf_full_" + std::to_string(::getpid()));
  const std::string mnt = (dir / "disk").string();
  std::filesystem::create_directories(mnt);
  std::ofstream(dir / "run.sh") << "mount -t tmpfs -o size=40k sweep-mtf-full '" << mnt << "' || exit 90\n"
                                << SWEEP_BINARY << " mtf --bokeh bowl --n-s 3 --n-m 5 --plot '" << mnt << "/p.png' > /dev/null 2> '"
                                << dir.string() << "/err'\necho $? > '" << dir.string() << "/rc'\nls -A '" << mnt << "' > '"
                                << dir.string() << "/ls'\n";
  REQUIRE(std::system(("unshare -m sh '" + (dir / "run.sh").string() + "'").c_str()) == 0);
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  const std::string err = slurp(dir / "err");
  INFO(err);
  CHECK(slurp(dir / "rc") == "2\n");
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK(err.find("No space left on device") != std::string::npos);
  CHECK(slurp(dir / "ls").empty());
  std::filesystem::remove_all(dir);
}
