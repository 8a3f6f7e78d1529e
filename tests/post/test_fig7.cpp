// The paper's Fig. 7 experiment (scripts/fig7 --quick: one 256² image, s ∈ {0, S/2}, speeds
// {0, M/2}, the three bokehs, PSFs from `sweep psf`) and its qualitative findings. About 30 s of
// CLI calls on 2 cores.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "post_test_support.h"

namespace {

using Key = std::tuple<std::string, double, double>;  // bokeh, s, speed

std::map<Key, double> run_fig7() {
  sweep::post::test::TempDir dir;
  std::string cmd = std::string("cd '") + SWEEP_SOURCE_DIR + "' && SWEEP='" + SWEEP_BINARY + "' /usr/bin/python3 scripts/fig7 '" +
                    dir.path.string() + "' --quick > '" + dir.file("log") + "' 2>&1";
  int status = std::system(cmd.c_str());
  std::ifstream log(dir.file("log"));
  std::stringstream ls;
  ls << log.rdbuf();
  INFO("fig7 output:\n" << ls.str());
  REQUIRE(status == 0);
  std::ifstream csv(dir.file("fig7.csv"));
  std::string line;
  REQUIRE(std::getline(csv, line));
  CHECK(line == "bokeh,s,speed,psnr");
  std::map<Key, double> psnr;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string bokeh, s, speed, p;
    std::getline(ss, bokeh, ',');
    std::getline(ss, s, ',');
    std::getline(ss, speed, ',');
    std::getline(ss, p, ',');
    psnr[{bokeh, std::stod(s), std::stod(speed)}] = std::stod(p);
  }
  CHECK(std::ifstream(dir.file("fig7.png")).good());
  return psnr;
}

// --quick simulates s in {0, S/2} and speeds {0, M/2} = {0, 50} px/s.
void check_findings(std::map<Key, double>& p) {
  REQUIRE(p.size() == 12);
  auto at = [&](const char* b, double s, double v) { return p.at({b, s, v}); };
  for (double s : {0.0, 0.5}) {
    INFO("s = " << s);
    // The conventional sweep deteriorates with speed: measured -12.8 dB at s = 0 and -5.4 dB at
    // s = S/2 (camera.png, 256²); a 1 dB margin is far below that and far above run-to-run noise.
    CHECK(at("disc", s, 50) < at("disc", s, 0) - 1.0);
    // The clipped bowl loses light (eta = 0.4375): never better than the ideal bowl. 0.05 dB allows
    // for the power-law prior being fitted to a different noisy input.
    CHECK(at("clipped_bowl", s, 0) <= at("bowl", s, 0) + 0.05);
    CHECK(at("clipped_bowl", s, 50) <= at("bowl", s, 50) + 0.05);
    // ... but keeps its motion invariance: its drop with speed stays within 2 dB of the bowl's
    // (measured 1.5 and 0.4 dB) and below the disc's (12.8 and 5.4 dB).
    double drop_bowl = at("bowl", s, 0) - at("bowl", s, 50), drop_clipped = at("clipped_bowl", s, 0) - at("clipped_bowl", s, 50);
    double drop_disc = at("disc", s, 0) - at("disc", s, 50);
    CHECK(std::abs(drop_clipped - drop_bowl) < 2.0);
    CHECK(drop_clipped < drop_disc);
  }
  // Better worst case: the minimum PSNR over depths and speeds is higher for the bowl (the paper's
  // main claim; measured 16.04 against 15.46 dB).
  auto worst = [&](const char* b) {
    double w = 1e9;
    for (auto& [k, v] : p)
      if (std::get<0>(k) == b) w = std::min(w, v);
    return w;
  };
  CHECK(worst("bowl") > worst("disc"));
}

}  // namespace

TEST_CASE("Fig. 7 quick: disc falls with speed, bowl has the better worst case, clipped bowl tracks it below", "[fig7]") {
  auto p = run_fig7();
  check_findings(p);
}
