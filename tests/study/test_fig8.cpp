// scripts/fig8 --quick: the chart of Fig. 8/9 ray traced at s ∈ {0, S/2}, |m| ∈ {0, M/2} on a 256²
// crop at 64 spp, beside the convolution experiment (scripts/fig7) on the same chart. About 90 s
// on 2 cores. At 64 spp the renders' MC noise (~1e-2) is ten times the sensor noise, so only the
// worst case, where the blur rather than the noise limits the deconvolution, is held to the
// paper's numbers here; the full grid is the heavy run of the README.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "tests/support/scenes.h"

namespace {

using Key = std::tuple<std::string, double, double>;  // camera, s, speed

std::map<Key, std::vector<double>> read_csv(const std::string& path, const std::string& header) {
  std::ifstream csv(path);
  std::string line;
  REQUIRE(std::getline(csv, line));
  CHECK(line == header);
  std::map<Key, std::vector<double>> out;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string cam, s, v, x;
    std::getline(ss, cam, ','), std::getline(ss, s, ','), std::getline(ss, v, ',');
    std::vector<double> values;
    while (std::getline(ss, x, ',')) values.push_back(std::stod(x));
    out[{cam, std::stod(s), std::stod(v)}] = values;
  }
  return out;
}

}  // namespace

TEST_CASE("fig8 --quick: the ray-traced chart keeps the paper's worst-case ordering and matches the convolution experiment", "[compare][slow_sanitized]") {
  const std::string dir = sweep::test::temp_dir("fig8_quick");
  std::string cmd = std::string("cd '") + SWEEP_SOURCE_DIR + "' && SWEEP='" + SWEEP_BINARY + "' /usr/bin/python3 scripts/fig8 '" + dir +
                    "' --quick > '" + dir + "/log' 2>&1";
  int status = std::system(cmd.c_str());
  std::ifstream log(dir + "/log");
  std::stringstream ls;
  ls << log.rdbuf();
  INFO("fig8 output:\n" << ls.str());
  REQUIRE(status == 0);
  auto psnr = read_csv(dir + "/fig8.csv", "camera,s,speed,psnr");
  CHECK(psnr.size() == 3 * 4 + 1);  // three focus sweeps on the 2 x 2 grid, the normal camera at the worst case
  for (const char* f : {"fig8.png", "fig9.png"}) CHECK(std::ifstream(dir + "/" + f).good());
  auto at = [&](const char* cam) { return psnr.at({cam, 0.5, 50})[0]; };
  // Worst case s = S/2, |m| = M/2 (measured at this size: bowl 13.79, clipped bowl 13.63, disc
  // 13.29, normal 12.83 dB): the paper's bowl >= clipped bowl > disc, and every focus sweep above
  // the normal camera, which cannot undo the motion.
  CHECK(at("bowl") >= at("clipped_bowl") - 0.05);
  CHECK(at("clipped_bowl") > at("disc") + 0.1);
  CHECK(at("disc") > at("normal"));
  // Away from occlusions a render is the convolution: at the worst case, where noise matters
  // least, the two agree within 1.5 dB even at 64 spp (measured -0.8, -1.3, -0.8 dB; at 4096 spp
  // on the same crop -0.07 dB for the disc and -0.05 for the bowl).
  auto vs = read_csv(dir + "/fig8_vs_fig7.csv", "camera,s,speed,psnr_render,psnr_convolution,difference");
  for (const char* cam : {"disc", "bowl", "clipped_bowl"}) {
    INFO(cam);
    CHECK(std::abs(vs.at({cam, 0.5, 50})[2]) < 1.5);
  }
}
