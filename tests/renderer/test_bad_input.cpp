// Bad input: each malformed scene or flag gives a one-line error naming the file and the JSON path
// (or the flag), exit code 2, and no output file.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

namespace {

const char* kGood = R"({
  "film": {"resolution": [8, 8]},
  "camera": {"type": "thin_lens", "fov": 40, "aperture_radius": 0.01, "focus_distance": 2},
  "materials": {"grey": {"type": "diffuse", "reflectance": [0.5, 0.5, 0.5]}},
  "objects": [
    {"name": "ball", "shape": {"type": "sphere", "center": [0, 0, -2], "radius": 0.5}, "material": "grey"},
    {"name": "lamp", "shape": {"type": "quad", "corner": [-1, 2, -3], "edge1": [2, 0, 0], "edge2": [0, 0, 2]},
     "emission": {"radiance": [5, 5, 5]}}
  ]
})";

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

struct Case {
  const char* what;
  std::string scene;    // scene text ("" = the good scene)
  std::string args;     // extra CLI arguments
  std::string expect;   // substring the error must contain (the JSON path or flag)
};

std::string replace(std::string s, const std::string& from, const std::string& to) {
  auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}

}  // namespace

TEST_CASE("the good scene of the bad-input table renders", "[badinput][cli]") {
  std::string dir = temp_dir("good");
  std::ofstream(dir + "/s.json") << kGood;
  auto r = run_sweep("render " + dir + "/s.json -o " + dir + "/out.exr --quiet");
  CHECK(r.exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/out.exr"));
  CHECK(std::filesystem::exists(dir + "/out.png"));
  // An OBJ's mtllib is never opened (the scene gives materials): /dev/zero there cannot hang it.
  // The number check takes every form OBJ writers use: signs, exponents, a leading point, vertex
  // colours, comments, CRLF and CR line ends, FLT_MAX's shortest form, an underflow to 0; and
  // the `vn nan nan nan` exporters write for a degenerate face (the face's own normal is used).
  std::ofstream(dir + "/m.obj") << "mtllib /dev/zero\r\nv -1 -1 -3 # a corner\nv +1 -1e0 -3 0.5 0.5 0.5\rv 0 1 -.3E+1\n"
                                   "vt 1e-400 3.4028235e38\nvn nan nan nan\nf 1/1/1 2/1/1 3/1/1\n";
  std::ofstream(dir + "/obj.json") << replace(kGood, "{\"type\": \"sphere\", \"center\": [0, 0, -2], \"radius\": 0.5}", "{\"type\": \"obj\", \"file\": \"m.obj\"}");
  r = run_sweep_bounded("render " + dir + "/obj.json -o " + dir + "/obj.exr --quiet");
  CHECK_FALSE(r.timed_out);
  CHECK(r.exit_code == 0);
  // Extensions compare without case, in every command (the rule of renderer/image_io.h).
  r = run_sweep("render " + dir + "/s.json -o " + dir + "/OUT.EXR --preview " + dir + "/OUT.PNG --quiet");
  CHECK(r.exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/OUT.EXR"));
}

TEST_CASE("malformed scenes and flags: one-line error, exit code 2, no output", "[badinput][cli]") {
  std::string g = kGood;
  const std::vector<Case> cases = {
      {"invalid JSON", replace(g, "\"film\"", "film"), "", "invalid JSON"},
      {"unknown top-level key", replace(g, "\"film\"", "\"flim\": {}, \"film\""), "", "flim: unknown key"},
      {"newline inside a key: the message shows it escaped", replace(g, "\"film\"", "\"fi\\nlm\": {}, \"film\""), "", "fi\\nlm: unknown key"},
      {"number beyond a double in the scene", replace(g, "\"fov\": 40", "\"fov\": 1e400"), "", "invalid JSON: number overflow parsing '1e400'"},
      {"number beyond a double through --set", "", "--set camera.fov=1e400", "--set camera.fov=1e400: number out of range"},
      {"an RGB and a scale that each fit a float but overflow together", replace(g, "\"radiance\": [5, 5, 5]", "\"radiance\": {\"rgb\": [1e30, 1, 1], \"scale\": 1e30}"), "", "objects[1].emission.radiance: values up to 1e20"},
      {"an emitter RGB whose 2 max scaling overflows", replace(g, "\"radiance\": [5, 5, 5]", "\"radiance\": [3e38, 1, 1]"), "", "objects[1].emission.radiance: values up to 1e20"},
      {"a blackbody scale beyond the film's sums", replace(g, "\"radiance\": [5, 5, 5]", "\"radiance\": {\"blackbody\": 5000, \"scale\": 1e30}"), "", "objects[1].emission.radiance: values up to 1e20"},
      {"an unknown RGB upsampling", replace(g, "\"radiance\": [5, 5, 5]", "\"radiance\": {\"rgb\": [5, 5, 5], \"upsampling\": \"pbrt\"}"), "", "objects[1].emission.radiance.upsampling"},
      {"zero-area emitter", replace(g, "\"edge2\": [0, 0, 2]", "\"edge2\": [0, 0, 0]"), "", "objects[1].shape.edge2: edges are parallel or zero"},
      {"emitter whose area underflows", replace(g, "\"edge2\": [0, 0, 2]", "\"edge2\": [1e-30, 0, 1e-30]"), "", "objects[1].shape.edge2"},
      // /proc's files are "regular" with size 0, and /proc/kmsg blocks a reader forever.
      {"texture that is /proc/kmsg", replace(g, "\"reflectance\": [0.5, 0.5, 0.5]", "\"reflectance\": {\"texture\": \"image\", \"file\": \"/proc/kmsg\"}"), "", "materials.grey.reflectance.file: empty file (size 0): /proc/kmsg"},
      {"texture that is /dev/zero", replace(g, "\"reflectance\": [0.5, 0.5, 0.5]", "\"reflectance\": {\"texture\": \"image\", \"file\": \"/dev/zero\"}"), "", "materials.grey.reflectance.file: not a regular file"},
      {"environment map that is a folder", replace(g, "\"objects\"", "\"lights\": [{\"type\": \"environment_map\", \"file\": \"/tmp\"}], \"objects\""), "", "lights[0].file: is a directory"},
      {"misspelt camera key", replace(g, "\"fov\"", "\"fvo\""), "", "camera.fvo: unknown key"},
      {"wrong type", replace(g, "\"fov\": 40", "\"fov\": \"wide\""), "", "camera.fov: expected a number"},
      {"negative radius", replace(g, "\"radius\": 0.5", "\"radius\": -0.5"), "", "objects[0].shape.radius"},
      {"albedo above 1", replace(g, "[0.5, 0.5, 0.5]", "[1.5, 0.5, 0.5]"), "", "materials.grey.reflectance"},
      {"unknown material name", replace(g, "\"material\": \"grey\"", "\"material\": \"gray\""), "", "objects[0].material"},
      {"unknown camera type", replace(g, "\"thin_lens\"", "\"fisheye\""), "", "camera.type"},
      {"unknown bokeh", replace(g, "\"focus_distance\": 2", "\"focus_distance\": 2, \"bokeh\": {\"type\": \"heart\"}"), "", "camera.bokeh.type"},
      {"zero resolution", replace(g, "[8, 8]", "[0, 8]"), "", "film.resolution"},
      {"unknown filter type", replace(g, "[8, 8]}", "[8, 8], \"filter\": {\"type\": \"bicubic\"}}"), "", "film.filter.type"},
      {"negative filter radius", replace(g, "[8, 8]}", "[8, 8], \"filter\": {\"type\": \"mitchell\", \"radius\": -1}}"), "", "film.filter.radius"},
      {"NaN filter sigma through --set", "", "--set film.filter.type=gaussian_pbrt --set film.filter.sigma=nan", "film.filter.sigma"},
      {"sigma on a filter without one", replace(g, "[8, 8]}", "[8, 8], \"filter\": {\"type\": \"lanczos\", \"sigma\": 1}}"), "", "film.filter.sigma: unknown key"},
      {"missing OBJ file", replace(g, "{\"type\": \"sphere\", \"center\": [0, 0, -2], \"radius\": 0.5}", "{\"type\": \"obj\", \"file\": \"nowhere.obj\"}"), "", "objects[0].shape.file: file not found"},
      {"missing environment map", replace(g, "\"objects\"", "\"lights\": [{\"type\": \"environment_map\", \"file\": \"sky.exr\"}], \"objects\""), "", "lights[0].file"},
      {"bad motion", replace(g, "\"material\": \"grey\"}", "\"material\": \"grey\", \"motion\": {\"speed\": 3}}"), "", "objects[0].motion"},
      {"NaN through --set", "", "--set camera.fov=nan", "camera.fov: expected a number"},
      // The JSON parser quotes what it last read: a byte that is not UTF-8 is printed escaped.
      {"a name holding a byte that is not UTF-8", replace(g, "\"ball\"", "\"ba\xffll\""), "", "ill-formed UTF-8 byte; last read: '\"ba\\xff'"},
      {"--set into a missing array element", "", "--set objects[7].name=x", "objects[7]: no such array element"},
      // 60000 keys overflowed the stack (the JSON copies recurse once a level); 1000 are refused the same way.
      {"--set path deeper than scenes may nest", "", "--set a" + repeat(".a", 999) + "=1", "path deeper than 64 levels"},
      {"negative spp", "", "--spp -3", "--spp"},
      // Each value fits its own check; together they give ray origins of 1e30 m, which Embree would
      // abort on (the tracer lets such rays miss; the loader refuses the camera first).
      {"an aperture that combines into untraceable rays", "", "--set camera.aperture_radius=1e30",
       "camera: the parameters combine into rays that cannot be traced"},
      {"radius that underflows a float", replace(g, "\"radius\": 0.5", "\"radius\": 1e-50"), "", "objects[0].shape.radius: value 1e-50 does not fit a float"},
      {"radius that overflows a float", replace(g, "\"radius\": 0.5", "\"radius\": 1e39"), "", "objects[0].shape.radius: value 1e+39 does not fit a float"},
      {"vector entry that overflows a float", replace(g, "\"center\": [0, 0, -2]", "\"center\": [0, 1e39, -2]"), "", "objects[0].shape.center[1]"},
      {"transform steps that each fit a float but compose beyond one", replace(g, "\"material\": \"grey\"}", "\"material\": \"grey\", \"transform\": [{\"translate\": [3e38, 0, 0]}, {\"translate\": [3e38, 0, 0]}]}"), "", "objects[0].transform[1]: the transform composed up to this step overflows a float"},
      {"a velocity that carries the object beyond float range", replace(g, "\"material\": \"grey\"}", "\"material\": \"grey\", \"transform\": [{\"translate\": [3e38, 0, 0]}], \"motion\": {\"velocity\": [3e38, 0, 0]}}"), "", "objects[0].motion.velocity: the motion carries"},
      {"transform that overflows a float", replace(g, "\"material\": \"grey\"}", "\"material\": \"grey\", \"transform\": [{\"translate\": [1e39, 0, 0]}]}"), "", "objects[0].transform[0]"},
      {"blackbody too cold to emit visible light", replace(g, "\"radiance\": [5, 5, 5]", "\"radiance\": {\"blackbody\": 10}"), "", "objects[1].emission.radiance.blackbody"},
      {"film too large to allocate", replace(g, "[8, 8]", "[20000, 20000]"), "", "film.resolution: at most 2^28 pixels"},
      {"preview into a missing folder", "", "--preview /nonexistent/p.png", "--preview"},
      {"preview that is not an image", "", "--preview p.txt", "--preview"},
      {"NaN preview exposure", "", "--preview-exposure nan", "--preview-exposure"},
      {"missing scene file", "MISSING", "", "cannot open scene file"},
      {"more threads than make sense", "", "--threads 100000", "--threads"},
      {"seed beyond 2^53 (headers hold it as a number)", "", "--seed 9007199254740993", "--seed"},
      {"scene seed beyond 2^53", replace(g, "\"objects\"", "\"sampler\": {\"seed\": 9007199254740993}, \"objects\""), "", "sampler.seed"},
      {"preview exposure that is a word", "", "--preview-exposure sometimes", "--preview-exposure"},
      {"plugin that does not exist", replace(g, "\"objects\"", "\"plugins\": [\"nowhere/libx.so\"], \"objects\""), "", "plugins[0]: plugin"},
      {"plugin that is a folder", replace(g, "\"objects\"", "\"plugins\": [\"/tmp/\"], \"objects\""), "", "plugins[0]"},
      {"plugin that is a special file", replace(g, "\"objects\"", "\"plugins\": [\"/dev/zero\"], \"objects\""), "", "plugins[0]"},
      {"plugins not an array", replace(g, "\"objects\"", "\"plugins\": 3, \"objects\""), "", "plugins"},
      {"plugin by a name no folder has", replace(g, "\"objects\"", "\"plugins\": [\"no_such_plugin\"], \"objects\""), "", "SWEEP_PLUGIN_PATH"},
      {"--plugin that is not a library", "", "--plugin /etc/hostname", "--plugin /etc/hostname"},
      {"JSON nested 100000 deep (would overflow the parser's stack)", std::string(100000, '[') + std::string(100000, ']'), "", "nested deeper than 64"},
      {"deep nesting inside a note key", replace(g, "\"objects\"", "\"_note\": " + std::string(5000, '[') + std::string(5000, ']') + ", \"objects\""), "", "nested deeper than 64"},
      {"deep nesting through --set", "", "--set camera.fov=" + std::string(3000, '[') + std::string(3000, ']'), "nested deeper than 64"},
      {"resolution and AOVs that only together exceed memory", replace(replace(g, "[8, 8]", "[16384, 16384]"), "\"objects\"", "\"integrator\": {\"type\": \"path\", \"aovs\": [\"Z\", \"N\", \"albedo\", \"objectId\", \"motion\"]}, \"objects\""), "", "GiB of image: at most 4 GiB"},
  };
  for (const auto& c : cases) {
    std::string dir = temp_dir("bad");
    std::string scene = dir + "/scene.json";
    if (c.scene != "MISSING") std::ofstream(scene) << (c.scene.empty() ? g : c.scene);
    auto r = run_sweep_bounded("render " + scene + " -o " + dir + "/out.exr --quiet " + c.args);
    INFO(c.what << ": exit " << r.exit_code << ", stderr: " << r.err);
    CHECK_FALSE(r.timed_out);  // a bad input fails fast, under kHostileMiB of address space
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
    // One line: the message and its newline.
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    // Scene errors name the scene file; flag errors (expect starts with "--") name the flag.
    if (c.expect.rfind("--", 0) != 0 && c.scene != "MISSING") CHECK(r.err.find("scene.json") != std::string::npos);
    // Nothing written, not even a temporary.
    int files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename() != "scene.json";
    CHECK(files == 0);
  }
}

TEST_CASE("broken files a scene refers to: one-line error naming the scene and the JSON path, exit 2, no output", "[badinput][cli]") {
  // Files that exist but cannot be used: tinyobjloader only warns about face indices past the
  // vertex list (reading them would overrun), and an image codec's error can span lines.
  struct FileCase {
    const char* what;
    std::string file, content, scene_from, scene_to, expect;
  };
  const std::string ball = "{\"type\": \"sphere\", \"center\": [0, 0, -2], \"radius\": 0.5}";
  const std::vector<FileCase> cases = {
      {"OBJ face past the vertex list", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", ball,
       "{\"type\": \"obj\", \"file\": \"m.obj\"}", "objects[0].shape.file: "},
      {"OBJ normal index past the list", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//4\n", ball,
       "{\"type\": \"obj\", \"file\": \"m.obj\"}", "objects[0].shape.file: "},
      // tinyobjloader reads what it cannot parse as 0: the vertex would move to the origin silently.
      {"OBJ vertex that is NaN", "m.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ball,
       "{\"type\": \"obj\", \"file\": \"m.obj\"}", "m.obj: line 1: 'nan' is not a finite number"},
      // Old Mac line ends (CR only), which tinyobjloader reads as lines too.
      {"OBJ vertex that is not a number, CR line ends", "m.obj", "# exported\rv 0 0 0\rv 1 0 0\rv 0 1 x1\rf 1 2 3\r", ball,
       "{\"type\": \"obj\", \"file\": \"m.obj\"}", "m.obj: line 4: 'x1' is not a finite number"},
      {"OBJ texture coordinate with a decimal comma", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0,5 0\nf 1/1 2/1 3/1\n", ball,
       "{\"type\": \"obj\", \"file\": \"m.obj\"}", "m.obj: line 4: '0,5' is not a finite number"},
      {"corrupt environment map", "sky.png", "this is not a PNG", "\"objects\"",
       "\"lights\": [{\"type\": \"environment_map\", \"file\": \"sky.png\"}], \"objects\"", "lights[0].file: "},
      // With the whole signature libpng itself decodes, and prints its own error line to stderr.
      {"corrupt PNG past its signature", "t.png", "\x89PNG\r\n\x1a\n garbage", "\"reflectance\": [0.5, 0.5, 0.5]",
       "\"reflectance\": {\"texture\": \"image\", \"file\": \"t.png\"}", "materials.grey.reflectance.file: "},
      {"corrupt texture", "t.png", "\x89PNG garbage", "\"reflectance\": [0.5, 0.5, 0.5]",
       "\"reflectance\": {\"texture\": \"image\", \"file\": \"t.png\"}", "materials.grey.reflectance.file: "},
      // A 30-byte PPM whose header claims 20000 x 20000: refused from the header (4.47 GiB decoded
      // against the 2 GiB limit) before the decoder allocates anything.
      {"texture header claiming 20000x20000", "t.ppm", "P6\n20000 20000\n255\nxyz", "\"reflectance\": [0.5, 0.5, 0.5]",
       "\"reflectance\": {\"texture\": \"image\", \"file\": \"t.ppm\"}", "needs 4.47 GiB decoded"},
      {"texture with a NaN texel", "t.pfm", std::string("PF\n1 1\n-1.0\n") + std::string("\x00\x00\xc0\x7f\x00\x00\xc0\x7f\x00\x00\xc0\x7f", 12),
       "\"reflectance\": [0.5, 0.5, 0.5]", "\"reflectance\": {\"texture\": \"image\", \"file\": \"t.pfm\"}", "is NaN"},
  };
  for (const auto& c : cases) {
    std::string dir = temp_dir("badfile");
    std::ofstream(dir + "/" + c.file) << c.content;
    std::ofstream(dir + "/scene.json") << replace(kGood, c.scene_from, c.scene_to);
    auto r = run_sweep_bounded("render " + dir + "/scene.json -o " + dir + "/out.exr --quiet");
    INFO(c.what << ": exit " << r.exit_code << ", stderr: " << r.err);
    CHECK_FALSE(r.timed_out);  // a bad input fails fast, under kHostileMiB of address space
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("scene.json") != std::string::npos);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    int files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename() != "scene.json" && e.path().filename() != c.file;
    CHECK(files == 0);
  }
}

TEST_CASE("an EXR whose header claims an attribute bigger than the file: one line, exit 2, before OpenEXR allocates it", "[badinput][cli]") {
  // libFuzzer's finding: a 654-byte EXR whose "Software" string claimed 1.95 GB made OpenEXR
  // allocate and clear it (2.5 GB, seconds). Here a real EXR's attribute size is patched the same way.
  std::string dir = temp_dir("exr_lies");
  auto r = run_sweep("psf --size 9 --A 4 -o " + dir + "/psf.exr");
  REQUIRE(r.exit_code == 0);
  std::string bytes;
  {
    std::ifstream in(dir + "/psf.exr", std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  const std::string key = std::string("software") + '\0' + "string" + '\0';
  const size_t at = bytes.find(key);
  REQUIRE(at != std::string::npos);
  for (int k = 0; k < 4; ++k) bytes[at + key.size() + size_t(k)] = k == 3 ? '\x74' : '\xff';  // 0x74ffffff bytes
  std::ofstream(dir + "/lies.exr", std::ios::binary) << bytes;
  std::ofstream(dir + "/lies.tif", std::ios::binary) << bytes;  // OpenImageIO would find the EXR by its magic
  for (const std::string& cmd : {"convolve " + dir + "/lies.exr --psf " + dir + "/psf.exr -o " + dir + "/out.exr",
                                "convolve " + dir + "/psf.exr --psf " + dir + "/lies.exr -o " + dir + "/out.exr",
                                "convolve " + dir + "/lies.tif --psf " + dir + "/psf.exr -o " + dir + "/out.exr"}) {
    r = run_sweep_bounded(cmd);
    INFO(cmd << " -> " << r.err);
    CHECK_FALSE(r.timed_out);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(": EXR header: attribute software claims 1962934271 bytes") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir + "/out.exr"));
  }
}

TEST_CASE("special files as the scene and signals mid-render: one line, exit 2 (or 130 / 143), no file left", "[badinput][cli]") {
  std::string dir = temp_dir("special");
  std::string fifo = dir + "/scene.json";
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  // /dev/zero grows without end and a FIFO with no writer blocks: both are refused at once.
  for (const std::string& f : {std::string("/dev/zero"), fifo, std::string("/proc/self")}) {
    auto r = run_sweep_bounded("render " + f + " -o " + dir + "/out.exr --quiet");
    INFO(f << ": " << r.err);
    CHECK_FALSE(r.timed_out);  // a bad input fails fast, under kHostileMiB of address space
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("not a regular file") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  std::filesystem::remove(fifo);
  // SIGINT, SIGTERM and SIGHUP during a long render: the temporaries go, one line, 128 + signal.
  // Then SIGHUP once more with it ignored at the start, as nohup starts a command: it must run on
  // (SIGTERM ends it).
  for (int sig : {SIGINT, SIGTERM, SIGHUP, 0}) {
    pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      if (sig == 0) signal(SIGHUP, SIG_IGN);
      int null = open("/dev/null", O_WRONLY);
      dup2(null, STDOUT_FILENO);
      execl(SWEEP_BINARY, SWEEP_BINARY, "render", "scenes/cornell.json", "-o", (dir + "/out.exr").c_str(), "--spp",
            "100000", "--quiet", (char*)nullptr);
      _exit(127);
    }
    sleep(1);
    int status = 0;
    if (sig == 0) {
      kill(pid, SIGHUP);
      sleep(1);
      CHECK(waitpid(pid, &status, WNOHANG) == 0);  // still rendering
      kill(pid, SIGTERM);
    } else {
      kill(pid, sig);
    }
    waitpid(pid, &status, 0);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + (sig == 0 ? SIGTERM : sig));
    auto entries = std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator());
    CHECK(entries == 0);
  }
}

TEST_CASE("too little memory for the process: exit 0, or one line 'not enough memory' and exit 2, nothing written", "[badinput][cli]") {
  // Address-space limits from where the process cannot start its libraries to where it renders:
  // every run either succeeds or says so in one line (Embree's device, TBB's arenas and the OIIO
  // module each fail to map at some limit; each once ended in "internal error", exit 1). Where the
  // limits fall depends on the machine's thread count, so the ladder is fine-grained and the test
  // only requires that some rung fails cleanly and some rung succeeds, for each preview: a PNG
  // (libpng, in the core: the process fits in ~200 MiB) and a JPEG (the OIIO module: ~450 MiB).
  if (kAddressSanitizer) {
    WARN("skipped: AddressSanitizer needs terabytes of address space");
    return;
  }
  std::string dir = temp_dir("lowmem");
  std::ofstream(dir + "/scene.json") << kGood;
  for (const std::string preview : {"png", "jpg"}) {
    int failed = 0, succeeded = 0;
    // 8 MiB rungs where the PNG run's libraries, Embree's threads and its scene build come to fit
    // (a limit of 192 MiB once caught an Embree build failing into std::terminate, exit 134).
    for (int mib = preview == "png" ? 64 : 320; mib <= 1280; mib += preview == "png" && mib < 512 ? 8 : 64) {
      auto r = run_sweep("render " + dir + "/scene.json -o " + dir + "/out.exr --preview " + dir + "/out." + preview + " --quiet --threads 2",
                         "prlimit --as=" + std::to_string(size_t(mib) << 20) + " -- ");
      INFO(preview << " preview, " << mib << " MiB: exit " << r.exit_code << ", stderr: " << r.err);
      if (r.err.find("error while loading shared libraries") != std::string::npos) continue;  // ld.so, before main()
      if (r.exit_code == 0) {
        ++succeeded;
        std::filesystem::remove(dir + "/out.exr");
        std::filesystem::remove(dir + "/out." + preview);
        continue;
      }
      ++failed;
      CHECK(r.exit_code == 2);
      CHECK(r.err.find("not enough memory") != std::string::npos);
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
      int files = 0;
      for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename() != "scene.json";
      CHECK(files == 0);
    }
    INFO(preview << " preview");
    CHECK(failed > 0);
    CHECK(succeeded > 0);
  }
}
