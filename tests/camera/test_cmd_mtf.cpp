// `sweep mtf` as a command: the --table1 --json contract, and bad input (one line, exit 2).
#include <catch2/catch.hpp>

#include <sys/wait.h>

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
  std::filesystem::remove_all(dir);
}
