// The post-processing subcommands as a user meets them: the `sweep` binary on files.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "post/convolve.h"
#include "post_test_support.h"
#include "renderer/image_io.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::post;
namespace fs = std::filesystem;

namespace {

struct Files {
  post::test::TempDir dir;
  std::string image, psf;
  Files() {
    image = dir.file("image.exr");
    psf = dir.file("psf.exr");
    Image img(48, 40, {"B", "G", "R"});
    Plane p = post::test::natural_like_image(48, 40, 13);
    for (int c = 0; c < 3; ++c) img.set_plane(c, p.px);
    img.metadata["sweep:camera.A"] = 100;
    write_exr(image, img);
    Plane k = post::test::disc_psf(2.0);
    Image kimg(k.width, k.height, {"Y"});
    kimg.data = k.px;
    write_exr(psf, kimg);
  }
};

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST_CASE("convolve, noise, deconvolve and metrics run end to end and keep the header", "[post][cli]") {
  Files f;
  std::string blurred = f.dir.file("blurred.exr"), noisy = f.dir.file("noisy.exr"), out = f.dir.file("out.exr");
  REQUIRE(post::test::run_sweep("convolve '" + f.image + "' --psf '" + f.psf + "' --boundary periodic -o '" + blurred + "'").exit_code == 0);
  REQUIRE(post::test::run_sweep("noise '" + blurred + "' --gaussian 0.001 --seed 3 -o '" + noisy + "'").exit_code == 0);
  auto r = post::test::run_sweep("deconvolve '" + noisy + "' --psf '" + f.psf +
                           "' --prior powerlaw --noise-sigma 0.001 --boundary periodic -o '" + out + "'");
  REQUIRE(r.exit_code == 0);
  Image d = read_image(out);
  CHECK(d.channels.size() == 3);
  CHECK(d.metadata["sweep:camera.A"] == 100);
  CHECK(d.metadata["sweep:deconvolve.method"] == "wiener");
  CHECK(d.metadata["sweep:deconvolve.noise_sigma"].get<double>() == Approx(0.001));
  auto before = nlohmann::json::parse(post::test::run_sweep("metrics '" + noisy + "' '" + f.image + "'").out);
  auto after = nlohmann::json::parse(post::test::run_sweep("metrics '" + out + "' '" + f.image + "' --register --crop 2").out);
  CHECK(after["psnr"].get<double>() > before["psnr"].get<double>());
  CHECK(after["shift"].size() == 2);
  CHECK(std::abs(after["shift"][0].get<double>()) < 0.05);  // a periodic Wiener result is not shifted

  std::string rl = f.dir.file("rl.exr");
  REQUIRE(post::test::run_sweep("deconvolve '" + blurred + "' --psf '" + f.psf + "' --method rl --iterations 20 --boundary taper -o '" + rl + "'").exit_code == 0);
  Image r2 = read_image(rl);
  CHECK(r2.metadata["sweep:deconvolve.method"] == "rl");
  CHECK(r2.metadata["sweep:deconvolve.iterations"] == 20);
}

TEST_CASE("bad input: one-line error naming the file or flag, exit code 2, no output file", "[post][cli]") {
  Files f;
  std::string out = f.dir.file("out.exr");
  // One NaN pixel would turn every FFT-based output into NaN: refused, naming the pixel.
  const std::string nan_pfm = f.dir.file("nan.pfm");
  {
    std::ofstream p(nan_pfm, std::ios::binary);
    p << "Pf\n16 16\n-1.0\n";
    for (int i = 0; i < 256; ++i) {
      float v = i == 3 * 16 + 4 ? std::nanf("") : 0.5f;
      p.write(reinterpret_cast<const char*>(&v), 4);
    }
  }
  // A header that claims 20000 x 20000 in a few bytes: refused before decoding.
  const std::string liar = f.dir.file("liar.ppm");
  std::ofstream(liar) << "P6\n20000 20000\n255\nxyz";
  struct Case {
    std::string args, must_name;
  } cases[] = {
      {"deconvolve '" + f.dir.file("missing.exr") + "' --psf '" + f.psf + "' --nsr 0.01 --prior constant -o '" + out + "'", "missing.exr"},
      {"deconvolve '" + f.image + "' --psf '" + f.dir.file("nopsf.exr") + "' --nsr 0.01 --prior constant -o '" + out + "'", "nopsf.exr"},
      {"deconvolve '" + f.image + "' --psf '" + f.psf + "' --noise-sigma nan -o '" + out + "'", "--noise-sigma"},
      {"deconvolve '" + f.image + "' --psf '" + f.psf + "' --prior constant --nsr -1 -o '" + out + "'", "--nsr"},
      {"deconvolve '" + f.image + "' --psf '" + f.psf + "' --noise-sigma 0.01 --boundary mirror -o '" + out + "'", "--boundary"},
      {"deconvolve '" + f.image + "' --psf '" + f.image + "' --noise-sigma 0.01 -o '" + out + "'", "image.exr"},  // 3-channel PSF
      {"convolve '" + f.image + "' --psf '" + f.psf + "' --boundary taper -o '" + out + "'", "--boundary"},
      {"noise '" + f.image + "' --gaussian nan --seed 1 -o '" + out + "'", "--gaussian"},
      {"deconvolve '" + f.image + "' --psf '" + f.psf + "' --method rl --iterations 100000000 -o '" + out + "'", "--iterations: expected a count in [1, 10000]"},
      {"noise '" + f.image + "' --gaussian 0.1 --poisson -5 --seed 1 -o '" + out + "'", "--poisson"},
      {"metrics '" + f.image + "' '" + f.image + "' --crop -3", "--crop"},
      {"metrics '" + f.image + "' '" + f.dir.file("gone.exr") + "'", "gone.exr"},
      {"deconvolve '" + nan_pfm + "' --psf '" + f.psf + "' --noise-sigma 0.01 -o '" + out + "'", "pixel (4, 12) of channel Y is NaN"},
      {"convolve '" + nan_pfm + "' --psf '" + f.psf + "' -o '" + out + "'", "is NaN"},
      {"convolve '" + liar + "' --psf '" + f.psf + "' -o '" + out + "'", "needs 4.47 GiB decoded, over the 2 GiB limit"},
      // libFuzzer's finding: a PNG whose header OpenImageIO cannot open without decoding (13 s).
      {"convolve '" SWEEP_SOURCE_DIR "/tests/fuzz/corpus/image/regression-png-20000sq-header-in-350-bytes.png' --psf '" + f.psf + "' -o '" + out + "'",
       "needs 4.47 GiB decoded, over the 2 GiB limit"},
      // One rule for output names (render, psf, convolve, deconvolve, noise): EXR data in a .exr.
      {"convolve '" + f.image + "' --psf '" + f.psf + "' -o '" + f.dir.file("x.png") + "'", "x.png: the file name must end in .exr"},
      {"noise '" + f.image + "' --gaussian 0.1 --seed 1 -o '" + f.dir.file("x.tif") + "'", "--output"},
      {"psf --bokeh bowl --A 10 --w 1 --T 1 --s 0 --size 11 -o '" + f.dir.file("x") + "'", "must end in .exr"},
      // The generated campaign's finding (scripts/hostile_campaign.py): the OTF's quadrature grows
      // with A·|w|·|f|·T; A = 1e9 ran for hours. Refused up front with the panel count.
      {"mtf --bokeh bowl --A 1e9 -o '" + f.dir.file("m.json") + "'", "A = 1e+09, |w| = 1, T = 1, |f| = 0.5 and |m| = 5e+08 need 2e+09 quadrature panels"},
      {"mtf --table1 --A 1e6", "quadrature panels per value (at most 10000)"},
      // The speed-axis curves reach 1.1·A|w|/2, beyond the sub-range the setup is checked for.
      {"mtf --bokeh disc --f 0.5 --A 5500 -o '" + f.dir.file("m.json") + "'", "|m| = 3025 need 1.16e+04 quadrature panels"},
      // The same campaign: a PSF's cost grows with the bokeh's area times its steps (A³ until it
      // fills the grid); psf --A 5000 and mtf --dft at A = 5000 ran past 120 s.
      {"psf --bokeh bowl --A 5000 --size 513 -o '" + f.dir.file("p.exr") + "'", "CPU-seconds (at most 30)"},
      {"mtf --bokeh bowl --A 5000 --dft -o '" + f.dir.file("m.json") + "'", "CPU-seconds (at most 30)"},
  };
  for (const auto& c : cases) {
    auto r = sweep::test::run_sweep_bounded(c.args);
    INFO(c.args << "\nstderr: " << r.err);
    CHECK_FALSE(r.timed_out);  // a bad input fails fast, under kHostileMiB of address space
    CHECK(r.exit_code == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(c.must_name) != std::string::npos);
    CHECK(!fs::exists(out));
  }
}

TEST_CASE("too little memory for convolve and deconvolve: exit 0, or one line 'not enough memory' and exit 2, nothing written, no hang", "[post][cli]") {
  // FFTW neither checks that its pool's threads started (a 512² convolution once waited forever
  // for one that had not, at ~200 MiB) nor survives a failed allocation of its own (it asserts:
  // exit 134 at 68-80 MiB). The ladder steps 4 MiB from where the libraries load to where every
  // command fits, so each rung lands somewhere in planning, threading or execution; every run must
  // finish within the time limit and either succeed or say so.
  if (sweep::test::kAddressSanitizer) {
    WARN("skipped: AddressSanitizer needs terabytes of address space");
    return;
  }
  post::test::TempDir dir;
  const std::string image = dir.file("image.exr"), psf = dir.file("psf.exr"), out = dir.file("out.exr");
  Image img(512, 512, {"B", "G", "R"});
  Plane p = post::test::natural_like_image(512, 512, 5);
  for (int c = 0; c < 3; ++c) img.set_plane(c, p.px);
  write_exr(image, img);
  Plane k = post::test::disc_psf(10.0);
  Image kimg(k.width, k.height, {"Y"});
  kimg.data = k.px;
  write_exr(psf, kimg);
  const std::string inputs = " '" + image + "' --psf '" + psf + "' -o '" + out + "' --threads 2";
  for (const std::string cmd : {"convolve --boundary periodic", "deconvolve --noise-sigma 0.01", "deconvolve --method rl --iterations 3"}) {
    int failed = 0, succeeded = 0;
    for (int mib = 64; mib <= 224; mib += 4) {
      auto r = sweep::test::run_sweep(cmd + inputs, "timeout -s KILL 20 prlimit --as=" + std::to_string(size_t(mib) << 20) + " -- ");
      INFO(cmd << ", " << mib << " MiB: exit " << r.exit_code << " after " << r.seconds << " s, stderr: " << r.err);
      if (r.err.find("error while loading shared libraries") != std::string::npos) continue;  // ld.so, before main()
      if (r.exit_code == 0) {
        ++succeeded;
        fs::remove(out);
        continue;
      }
      ++failed;
      CHECK(r.exit_code == 2);  // not 134 (abort) nor 137 (killed by the time limit)
      CHECK(r.err.find("not enough memory") != std::string::npos);
      CHECK(count_lines(r.err) == 1);
      CHECK(!fs::exists(out));
    }
    INFO(cmd);
    CHECK(failed > 0);
    CHECK(succeeded > 0);
  }
}
