// One output convention for every command (the library issue): every EXR says what wrote it,
// header numbers are numbers, RGB with further channels gets an opaque A (so a converter's alpha is
// not Z), previews can expose themselves (a PSF render is not a black PNG), --help shows types and
// defaults without CLI11's meaningless ranges, and a key another plugin type takes says which.
#include <catch2/catch.hpp>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "renderer/image_io.h"
#include "renderer/install_paths.h"
#include "tests/support/scenes.h"

using namespace sweep;
using namespace sweep::test;

TEST_CASE("EXR convention: software, sweep:version, numeric seed, opaque A beside AOVs, on renders and PSFs", "[output][cli]") {
  std::string dir = temp_dir("convention");
  auto r = run_sweep("render scenes/point_source.json -o " + dir + "/a.exr --spp 4 --seed 7 --quiet --no-preview "
                     "--set film.resolution=[33,33] --set 'integrator.aovs=[\"Z\"]' --set camera.sensor_width=0.00033");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  {
    Imf::InputFile in((dir + "/a.exr").c_str());
    const Imf::Header& h = in.header();
    auto* sw = h.findTypedAttribute<Imf::StringAttribute>("software");
    REQUIRE(sw != nullptr);
    CHECK(sw->value().rfind("sweep ", 0) == 0);
    CHECK(h.findTypedAttribute<Imf::StringAttribute>("sweep:version") != nullptr);
    // Seeds and counts are always doubles (one type per key whatever the value; exact to 2^53).
    auto* seed = h.findTypedAttribute<Imf::DoubleAttribute>("sweep:seed");
    REQUIRE(seed != nullptr);
    CHECK(seed->value() == 7);
    CHECK(h.findTypedAttribute<Imf::DoubleAttribute>("sweep:nonfiniteSamples") != nullptr);
    CHECK(h.findTypedAttribute<Imf::IntAttribute>("sweep:spp") != nullptr);
    // sweep:scene records the sampler as rendered (--spp 4 --seed 7), not the scene file's own.
    auto* described = h.findTypedAttribute<Imf::StringAttribute>("sweep:scene");
    REQUIRE(described != nullptr);
    const json scene = json::parse(described->value());
    CHECK(scene["sampler"]["spp"] == 4);
    CHECK(scene["sampler"]["seed"] == 7);
  }
  // In the file: an opaque A (what a viewer or `oiiotool -o x.png` takes as alpha); read back by
  // Sweep (the post commands), it is dropped again, not treated as data.
  {
    Imf::InputFile in((dir + "/a.exr").c_str());
    CHECK(in.header().channels().findChannel("A") != nullptr);
    CHECK(in.header().findTypedAttribute<Imf::IntAttribute>("sweep:syntheticAlpha") != nullptr);
  }
  Image img = read_image(dir + "/a.exr");
  CHECK(img.channel_index("A") < 0);
  CHECK(img.channel_index("Z") >= 0);
  CHECK(img.metadata.count("sweep:syntheticAlpha") == 0);

  auto p = run_sweep("psf --bokeh bowl --size 17 -o " + dir + "/psf.exr");
  REQUIRE(p.exit_code == 0);
  Imf::InputFile in((dir + "/psf.exr").c_str());
  CHECK(in.header().findTypedAttribute<Imf::StringAttribute>("software") != nullptr);
  CHECK(read_image(dir + "/psf.exr").channel_index("A") < 0);  // a one-channel PSF needs no alpha
}

TEST_CASE("preview exposure auto: a point-source render gives a visible PNG, a fixed 0 EV a nearly black one", "[output][cli]") {
  std::string dir = temp_dir("autoexp");
  // The emitter of radiance 1 spread by a bowl PSF over ~100² px: pixels of ~1e-3.
  std::string base = "render scenes/point_source.json --spp 16 --quiet --set film.resolution=[101,101] "
                     "--set camera.sensor_width=0.00101 --set objects[0].placement.s=0.5 --set camera.bokeh.type=bowl";
  REQUIRE(run_sweep(base + " -o " + dir + "/auto.exr --preview-exposure auto").exit_code == 0);
  REQUIRE(run_sweep(base + " -o " + dir + "/fixed.exr").exit_code == 0);
  auto mean_of = [](const Image& im) {
    double m = 0;
    for (float v : im.data) m += v;
    return m / double(im.data.size());
  };
  Image exr = read_image(dir + "/auto.exr");
  // The chosen exposure maps the 99th percentile of the lit pixels to 1: brighter than 0 EV (the
  // bowl PSF's peak is bright, its wide skirt dark), and the PNG's lit area follows.
  float ev = auto_preview_exposure(exr);
  INFO("auto EV " << ev);
  CHECK(ev > 1);
  CHECK(ev < 20);
  CHECK(mean_of(read_image(dir + "/auto.png")) > 2 * mean_of(read_image(dir + "/fixed.png")));
  auto bad = run_sweep(base + " -o " + dir + "/x.exr --preview-exposure often");
  CHECK(bad.exit_code == 2);
  CHECK_FALSE(std::filesystem::exists(dir + "/x.exr"));
}

TEST_CASE("--help shows defaults and plain ranges, and a key of another camera type names the types that take it", "[output][cli]") {
  auto h = run_sweep("render --help");
  REQUIRE(h.exit_code == 0);
  CHECK(h.out.find("4611686018427387904") == std::string::npos);
  CHECK(h.out.find("1073741824]") == std::string::npos);
  CHECK(h.out.find("0 to 256=0") != std::string::npos);
  auto p = run_sweep("psf --help");
  CHECK(p.out.find("--A NUMBER=100") != std::string::npos);
  CHECK(p.out.find("--m X,Y=0,0") != std::string::npos);
  auto e = run_sweep("render scenes/point_source.json -o /tmp/never_written.exr --set camera.type=thin_lens");
  CHECK(e.exit_code == 2);
  CHECK(e.err.find("camera.focus_far: unknown key for camera type \"thin_lens\" (taken by focus_sweep)") != std::string::npos);
}

TEST_CASE("EXR and preview are one transaction: a preview that cannot be renamed leaves the old EXR as it was", "[output][cli]") {
  std::string dir = temp_dir("transaction");
  std::string base = "render scenes/point_source.json -o " + dir + "/out.exr --spp 4 --quiet --set film.resolution=[17,17] "
                     "--set camera.sensor_width=0.00017";
  REQUIRE(run_sweep(base + " --seed 1 --no-preview").exit_code == 0);
  auto slurp = [](const std::string& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string before = slurp(dir + "/out.exr");
  std::filesystem::create_directory(dir + "/out.png");  // the preview's rename will fail
  auto r = run_sweep(base + " --seed 2");
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(slurp(dir + "/out.exr") == before);
  auto entries = std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator());
  CHECK(entries == 2);  // out.exr and the out.png folder: no temporaries left
}

TEST_CASE("PNG preview: libpng's bytes read back by OpenImageIO are the sRGB encoding exactly, and no module is loaded", "[output][cli]") {
  std::string dir = temp_dir("png_preview");
  // Every 8-bit level of the curve and beyond it: 0 to 1.2 linear, plus NaN, inf and a negative.
  Image rgb(64, 5, {"R", "G", "B"});
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      rgb.at(x, y, 0) = float(x + 64 * y) / 266.f;
      rgb.at(x, y, 1) = float(319 - x - 64 * y) / 266.f;
      rgb.at(x, y, 2) = x == 0 ? std::numeric_limits<float>::quiet_NaN() : x == 1 ? std::numeric_limits<float>::infinity() : x == 2 ? -1.f : 0.25f;
    }
  const std::string module = library_dir() + "/libsweep_oiio.so";
  write_png_preview(dir + "/p.png", rgb, 0.f);
  // RTLD_NOLOAD: a handle only if the module is already mapped. This test process has not read an
  // image yet, so the encoder must have done without it.
  CHECK(dlopen(module.c_str(), RTLD_NOW | RTLD_NOLOAD) == nullptr);
  Image back = read_image(dir + "/p.png");
  REQUIRE(back.width == rgb.width);
  REQUIRE(back.height == rgb.height);
  REQUIRE(back.nchannels() == 3);
  // The sRGB transfer curve written out independently of the library's; non-finite values are 0.
  auto byte_of = [](float v) {
    if (!std::isfinite(v)) v = 0;
    v = std::clamp(v, 0.f, 1.f);
    double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(double(v), 1 / 2.4) - 0.055;
    return std::lround(e * 255);
  };
  int mismatches = 0;
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x)
      for (int c = 0; c < 3; ++c)
        if (std::lround(back.at(x, y, c) * 255) != byte_of(rgb.at(x, y, c))) ++mismatches;
  CHECK(mismatches == 0);
  // A JPEG preview still goes through the module (and is written at all).
  write_png_preview(dir + "/p.jpg", rgb, 0.f);
  CHECK(read_image(dir + "/p.jpg").width == rgb.width);
}

TEST_CASE("outputs: a device, FIFO or planted symlink is never written through, a file-size limit is an error, a truncated plugin is refused", "[output][cli]") {
  std::string dir = temp_dir("special_outputs");
  // A FIFO (or a device) named as the output: refused before any work, and left as it was (the
  // rename would have replaced it; as root, /dev/full became a regular file).
  const std::string fifo = dir + "/out.exr";
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  auto r = run_sweep("psf --size 17 --A 10 -o " + fifo);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("exists and is not a regular file") != std::string::npos);
  struct stat st {};
  REQUIRE(::lstat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  // So is a symlink to a device (what /dev/stdout is): the rename would replace the link itself.
  const std::string link = dir + "/link.exr";
  REQUIRE(::symlink("/dev/null", link.c_str()) == 0);
  r = run_sweep("psf --size 17 --A 10 -o " + link);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("exists and is not a regular file") != std::string::npos);
  REQUIRE(::lstat(link.c_str(), &st) == 0);
  CHECK(S_ISLNK(st.st_mode));

  // The temporary is created exclusively under a random name. Under the old name (the pid and a
  // per-process counter) a symlink planted beforehand was followed and its target overwritten:
  // plant one for each of this process's first 4096 counters, then write in-process.
  const std::string victim = dir + "/victim.txt";
  std::ofstream(victim) << "keep";
  for (int k = 0; k < 4096; ++k)
    REQUIRE(::symlink(victim.c_str(), (dir + "/.planted.tmp" + std::to_string(getpid()) + "_" + std::to_string(k) + ".exr").c_str()) == 0);
  Image small(4, 4, {"Y"});
  write_exr(dir + "/planted.exr", small);
  std::ifstream in(victim);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(content == "keep");
  REQUIRE(::lstat((dir + "/planted.exr").c_str(), &st) == 0);
  CHECK(S_ISREG(st.st_mode));
  CHECK(read_image(dir + "/planted.exr").width == 4);

  // ulimit -f: SIGXFSZ would kill the process (exit 153) with the partial temporary left behind.
  const std::string fs_dir = dir + "/fsize";
  std::filesystem::create_directories(fs_dir);
  r = run_sweep("render scenes/cornell_diffuse.json -o " + fs_dir + "/r.exr --spp 1 --set film.resolution=[16,16] --quiet", "prlimit --fsize=3000 -- ");
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(std::filesystem::is_empty(fs_dir));

  // A library cut short: dlopen would map segments past its end and die of SIGBUS (exit 135).
  const std::string lib = dir + "/libcut.so";
  {
    std::ifstream whole(SWEEP_BINARY, std::ios::binary);  // a PIE: the same ELF layout as a library
    std::string bytes(5000, '\0');
    whole.read(bytes.data(), std::streamsize(bytes.size()));
    std::ofstream(lib, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  }
  r = run_sweep("info scenes/cornell_diffuse.json --plugin " + lib);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("truncated or damaged ELF file") != std::string::npos);
}

TEST_CASE("an EXR whose data window starts at a negative or large origin reads into place", "[output]") {
  // read_exr once computed the frame buffer's base pointer with int × size_t arithmetic: a negative
  // origin wrapped the offset (UBSan, fuzz_image). Written here with OpenEXR itself, then read.
  std::string dir = temp_dir("datawindow");
  for (const Imath::V2i& origin : {Imath::V2i(-3, -2), Imath::V2i(1000, 70000)}) {
    const int w = 4, h = 3;
    Imath::Box2i dw(origin, origin + Imath::V2i(w - 1, h - 1));
    Imf::Header header(Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(7, 7)), dw);
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    std::vector<float> px(size_t(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) px[size_t(y) * w + x] = float(10 * x + y);
    const std::string path = dir + "/dw.exr";
    {
      Imf::OutputFile out(path.c_str(), header);
      Imf::FrameBuffer fb;
      fb.insert("Y", Imf::Slice::Make(Imf::FLOAT, px.data(), dw, sizeof(float), sizeof(float) * w));
      out.setFrameBuffer(fb);
      out.writePixels(h);
    }
    Image img = read_image(path);
    INFO("origin " << origin.x << ", " << origin.y);
    REQUIRE(img.width == w);
    REQUIRE(img.height == h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) CHECK(img.at(x, y, 0) == float(10 * x + y));
  }
}

TEST_CASE("an output's temporary renamed away or replaced by a symlink after its creation: nothing written through it, nothing renamed", "[output]") {
  // In a folder other users can write to (without the sticky bit), the temporary's name can be
  // swapped for a symlink between its exclusive creation and the write. The writers used to reopen
  // the temporary by name and so wrote into the symlink's target; they now write through the
  // descriptor the creation returned, and commit() renames only the file it created.
  std::string dir = temp_dir("swapped_temporary");
  const std::string victim = dir + "/victim.txt";
  auto read_all = [](const std::string& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  Image img(8, 5, {"R", "G", "B"});
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = float(i) * 0.25f;
  for (const char* kind : {"exr", "bytes", "unlinked"}) {
    INFO(kind);
    std::ofstream(victim) << "keep";
    const std::string final_path = dir + "/out." + std::string(kind);
    {
      AtomicOutput out(final_path);
      REQUIRE(::unlink(out.temp_path().c_str()) == 0);
      if (std::string(kind) == "unlinked") {  // renamed away: nothing at the name at all
        write_file_contents(out, "orphan", 6, final_path);
        CHECK_THROWS_WITH(out.commit(), Catch::Contains("was replaced by another file"));
        continue;
      }
      REQUIRE(::symlink(victim.c_str(), out.temp_path().c_str()) == 0);
      if (std::string(kind) == "exr") write_exr_contents(out, img, PixelType::Float, final_path);
      else write_file_contents(out, "overwritten", 11, final_path);
      CHECK(read_all(victim) == "keep");
      CHECK_THROWS_WITH(out.commit(), Catch::Contains("was replaced by another file"));
    }
    CHECK(!std::filesystem::exists(final_path));
    CHECK(read_all(victim) == "keep");
  }
  // Unswapped, the same calls write files that read back exactly (the EXR's line-offset table is
  // written through a seek back from OutputFile's destructor).
  const std::string good = dir + "/good.exr";
  {
    AtomicOutput out(good);
    write_exr_contents(out, img, PixelType::Float, good);
    out.commit();
  }
  Image back = read_image(good);
  REQUIRE(back.width == 8);
  REQUIRE(back.height == 5);
  CHECK(back.data == img.data);
  std::filesystem::remove_all(dir);
}

TEST_CASE("half EXR: values beyond half's range are stored as +-65504 and counted in the header, the render warns", "[output][cli]") {
  // Imath::half turns |v| >= 65520 into inf, and a deconvolution of an inf pixel is NaN everywhere
  // its PSF reaches: a bright light in a half EXR used to be written as inf without a word.
  std::string dir = temp_dir("half_range");
  Image img(5, 1, {"Y"});
  img.data = {1.f, 65519.f, 65520.f, -1e6f, std::numeric_limits<float>::infinity()};
  write_exr(dir + "/h.exr", img, PixelType::Half);
  Image back = read_image(dir + "/h.exr");
  CHECK(back.data[0] == 1.f);
  CHECK(back.data[1] == 65504.f);  // rounds to half's largest anyway: not counted
  CHECK(back.data[2] == 65504.f);
  CHECK(back.data[3] == -65504.f);
  CHECK(std::isinf(back.data[4]));  // an inf stays inf: it was one already
  CHECK(half_overflow_count(img) == 2);
  CHECK(back.metadata.value("sweep:halfClampedValues", 0.0) == 2.0);
  // Read back and written again as float, the count is not inherited: it describes a file's pixels.
  write_exr(dir + "/f.exr", back);
  CHECK(!read_image(dir + "/f.exr").metadata.contains("sweep:halfClampedValues"));

  // The render command: the light seen directly, its radiance scale 10^7 instead of 12.
  auto r = run_sweep("render scenes/cornell_diffuse.json -o " + dir + "/r.exr --spp 2 --quiet --no-preview --set film.resolution=[32,32] "
                     "film.pixel_type=half objects[5].emission.radiance.scale=1e7");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("values beyond half-float's range are stored as +-65504") != std::string::npos);
  Image rendered = read_image(dir + "/r.exr");
  CHECK(*std::max_element(rendered.data.begin(), rendered.data.end()) == 65504.f);
  CHECK(rendered.metadata.value("sweep:halfClampedValues", 0.0) > 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("plugins whose loading kills the process (a throwing initialiser, a truncated library it needs): one line, exit 2", "[output][cli]") {
  // dlopen runs static initialisers and maps the libraries a plugin needs: a throwing initialiser
  // ended sweep in std::terminate (exit 134), a dependency cut short killed it with SIGBUS (135).
  // They are now tried in a child process first. The libraries are compiled here with the system
  // compiler (skipped without one).
  if (std::system("command -v c++ > /dev/null 2>&1") != 0) {
    WARN("no c++ compiler on PATH; skipped");
    return;
  }
  const std::string dir = temp_dir("plugin_trial");
  std::ofstream(dir + "/throws.cpp") << "#include <stdexcept>\nstruct T { T() { throw std::runtime_error(\"init\"); } } t;\n";
  std::ofstream(dir + "/dep.cpp") << "#include <vector>\nstd::vector<int> big(100000, 7);\nextern \"C\" int dep_value() { return big[5]; }\n";
  std::ofstream(dir + "/user.cpp") << "extern \"C\" int dep_value();\nstruct U { int v; U() : v(dep_value()) {} } u;\n";
  // A finaliser that crashes ran at exit, after the command's output was written (exit 139): the
  // trial child closes the library again, so it runs there.
  std::ofstream(dir + "/final.cpp") << "#include <csignal>\nstruct F { ~F() { std::raise(SIGSEGV); } } f;\n";
  const std::string cd = "cd '" + dir + "' && ";
  REQUIRE(std::system((cd + "c++ -shared -fPIC -o libthrows.so throws.cpp && c++ -shared -fPIC -o libdep.so dep.cpp && "
                            "c++ -shared -fPIC -o libuser.so user.cpp -L. -ldep -Wl,-rpath,'$ORIGIN' && "
                            "c++ -shared -fPIC -o libfinal.so final.cpp && head -c 3000 libdep.so > cut && mv cut libdep.so").c_str()) == 0);
  struct Case {
    const char* lib;
    const char* expect;
  // (Under AddressSanitizer, whose SIGBUS handler a child cannot reset, the trial child exits 1
  // after ASan's report instead of dying of the signal: refused all the same, in other words.)
  } cases[] = {{"libthrows.so", "throws an exception"},
               {"libuser.so", test::kAddressSanitizer ? "trial process" : "killed a trial process (Bus error)"},
               {"libfinal.so", test::kAddressSanitizer ? "trial process" : "killed a trial process (Segmentation fault)"}};
  for (const Case& c : cases) {
    auto r = run_sweep("psf --plugin " + dir + "/" + c.lib + " --size 9 -o " + dir + "/never.exr");
    INFO(c.lib << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(!std::filesystem::exists(dir + "/never.exr"));
  }
  std::filesystem::remove_all(dir);
}
