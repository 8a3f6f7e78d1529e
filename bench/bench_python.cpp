// Benchmark "python": the overhead of a render through the Python module (`import sweep`,
// python/module.cpp: a worker thread, the caller polling for Ctrl-C and progress every 50 ms) over
// the same render in-process, as `sweep render` does it: cornell_diffuse.json, 256x256 at its 64 spp
// (quick: 64x64 at 4 spp), the same seed and threads. /usr/bin/python3 imports the module from
// python/ beside this binary (the build tree); without it the bench reports "skipped". C++ and
// Python renders alternate (one Python process per render, only the render call timed), so a
// change of the machine's load hits both alike, and the minima are compared.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "bench/bench.h"
#include "renderer/api.h"
#include "renderer/install_paths.h"
#include "renderer/process.h"

namespace sweep {
namespace {
namespace fs = std::filesystem;

nlohmann::json run(const BenchOptions& o) {
  fs::path module_dir = fs::read_symlink("/proc/self/exe").parent_path() / "python";
  bool built = false;
  std::error_code ec;
  if (fs::is_directory(module_dir, ec))
    for (auto& e : fs::directory_iterator(module_dir, ec))
      if (e.path().filename().string().rfind("sweep.", 0) == 0 && e.path().extension() == ".so") built = true;
  if (!built) return {{"skipped", "the Python module is not built (" + module_dir.string() + ")"}};
  const std::string scene_file = data_file("scenes/cornell_diffuse.json");
  const int size = o.quick ? 64 : 256, spp = o.quick ? 4 : 64, reps = o.quick ? 1 : 4;
  std::vector<std::string> sets = {"film.resolution=[" + std::to_string(size) + "," + std::to_string(size) + "]"};
  auto scene = load_scene(scene_file, sets);
  RenderOptions ro;
  ro.spp = spp;
  ro.threads = o.threads;
  ro.seed = 0;
  std::vector<double> cpp, py;
  fs::path out = fs::temp_directory_path() / ("sweep_bench_python_" + std::to_string(::getpid()) + ".json");
  const std::string script =
      "import json, sys, time\n"
      "sys.path.insert(0, sys.argv[1])\n"
      "import sweep\n"
      "scene = sweep.load_scene(sys.argv[2], {'film.resolution': [" + std::to_string(size) + ", " + std::to_string(size) + "]})\n"
      "t0 = time.perf_counter()\n"
      "sweep.render(scene, spp=" + std::to_string(spp) + ", seed=0, threads=" + std::to_string(o.threads) + ")\n"
      "json.dump(time.perf_counter() - t0, sys.stdout)\n";
  for (int r = 0; r < reps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    RenderResult res = render_image(*scene, ro);
    cpp.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    bool ok = run_process({"/usr/bin/python3", "-c", script, module_dir.string(), scene_file}, out.string());
    nlohmann::json t;
    if (ok) {
      std::ifstream f(out);
      t = nlohmann::json::parse(f, nullptr, false);
    }
    fs::remove(out, ec);
    if (!t.is_number()) throw std::runtime_error("bench python: /usr/bin/python3 failed to render through the module");
    py.push_back(t.get<double>());
  }
  double c = *std::min_element(cpp.begin(), cpp.end()), p = *std::min_element(py.begin(), py.end());
  return {{"size", size}, {"spp", spp}, {"repetitions", reps}, {"cpp_render_s_min", c}, {"python_render_s_min", p},
          {"cpp_render_s", cpp}, {"python_render_s", py}, {"overhead_percent", 100 * (p / c - 1)}};
}

BenchRegistration reg("python", "Render through the Python module vs in-process (cornell_diffuse, 256x256, 64 spp)", run);

}  // namespace
}  // namespace sweep
