// A full disk mid-write (issue #13, class 6): a render whose EXR or whose PNG preview does not fit
// exits 2 with one line naming the output the user asked for, leaves the previous EXR + preview
// pair byte for byte as it was, and leaves no temporary. The disk is a small tmpfs mounted in a
// private mount namespace (unshare -m: needs root; without it the test says so and skips). The
// filler sizes are computed from the free space and the first pair's sizes, so the EXR fits but
// the preview does not (the case that used to commit a truncated PNG with exit 0: libpng's stdio
// writes do not report ENOSPC), and then the EXR itself does not fit.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/scenes.h"

using namespace sweep::test;

namespace {

std::string slurp(const std::string& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("full disk: a preview or EXR that does not fit exits 2 in one line, the old pair intact, no temporaries", "[output][cli]") {
  if (geteuid() != 0 || std::system("unshare -m true > /dev/null 2>&1") != 0) {
    WARN("needs root and unshare -m to mount a small tmpfs; skipped");
    return;
  }
  const std::string dir = temp_dir("full_disk"), mnt = dir + "/disk";
  std::filesystem::create_directories(mnt);
  // 128x128 Cornell box at 1 spp: an EXR of ~200 kB, a preview of ~45 kB; the disk holds two pairs.
  const std::string render = std::string(SWEEP_BINARY) + " render '" SWEEP_SOURCE_DIR "/scenes/cornell.json' --set film.resolution=[128,128] "
                             "--spp 1 --quiet -o '" + mnt + "/out.exr'";
  std::ofstream(dir + "/run.sh") << "set -u\n"
      "M='" << mnt << "'; O='" << dir << "'\n"
      "mount -t tmpfs -o size=600k sweep-full \"$M\" || exit 90\n"
      << render << " --seed 1 || exit 91\n"
      "cp \"$M/out.exr\" \"$M/out.png\" \"$O/\"\n"
      "exr=$(stat -c %s \"$M/out.exr\"); png=$(stat -c %s \"$M/out.png\")\n"
      "for case in png exr; do\n"
      "  free=$(( $(stat -f -c '%a' \"$M\") * $(stat -f -c '%S' \"$M\") ))\n"
      "  if [ $case = png ]; then fill=$(( free - exr - png / 2 )); else fill=$(( free - exr / 2 )); fi\n"
      "  head -c $fill /dev/zero > \"$M/filler\"\n"
      "  " << render << " --seed 2 2> \"$O/err_$case\"; echo $? > \"$O/rc_$case\"\n"
      "  rm \"$M/filler\"\n"
      "  ls -A \"$M\" > \"$O/ls_$case\"\n"
      "  cmp -s \"$M/out.exr\" \"$O/out.exr\" && cmp -s \"$M/out.png\" \"$O/out.png\" && echo same > \"$O/intact_$case\"\n"
      "done\n"
      << render << " --seed 3; echo $? > \"$O/rc_ok\"\n"
      "cmp -s \"$M/out.exr\" \"$O/out.exr\" || echo new > \"$O/replaced_ok\"\n";
  int st = std::system(("unshare -m sh '" + dir + "/run.sh' > '" + dir + "/log' 2>&1").c_str());
  INFO(slurp(dir + "/log"));
  REQUIRE(WIFEXITED(st));
  REQUIRE(WEXITSTATUS(st) == 0);
  for (const char* c : {"png", "exr"}) {
    const std::string cs = c, err = slurp(dir + "/err_" + cs);
    INFO("case " << cs << ": " << err);
    CHECK(slurp(dir + "/rc_" + cs) == "2\n");
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
    // The message names the file the user asked for, not a temporary.
    CHECK(err.find(mnt + "/out." + cs + ":") != std::string::npos);
    CHECK(err.find(".tmp") == std::string::npos);
    CHECK(slurp(dir + "/intact_" + cs) == "same\n");
    CHECK(slurp(dir + "/ls_" + cs) == "out.exr\nout.png\n");
  }
  // With room again, the same command replaces the pair.
  CHECK(slurp(dir + "/rc_ok") == "0\n");
  CHECK(slurp(dir + "/replaced_ok") == "new\n");
  std::filesystem::remove_all(dir);
}
