// `sweep compare` (study/compare.h) on a reduced fish scene: a 160² crop of scenes/fish/fish.json
// (same camera and pixel pitch) with the floor and the yellow fish alone (s = -0.2, m = (50, 0):
// the fastest, in focus at t = -0.2 s, so a focus sweep restores it 10 px left of its t = 0
// place), 64 spp. The claims of docs/compare.md at this size; the full-size fish claims are the
// heavy test at the end.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <map>

#include "camera/psf_from_scene.h"
#include "renderer/api.h"
#include "renderer/error.h"
#include "study/compare.h"
#include "study/compare_scenes.h"
#include "study/psf_check.h"
#include "tests/support/scenes.h"

using namespace sweep;

namespace {

const std::string kFish = std::string(SWEEP_SOURCE_DIR) + "/scenes/fish/fish.json";

json fish_json() {
  std::ifstream f(kFish);
  return json::parse(f);
}

// The floor and the yellow fish on a 160² film, the fish at the film centre.
json small_fish() {
  json j = fish_json();
  j["film"]["resolution"] = {160, 160};
  j["camera"]["sensor_width"] = 0.0016;
  json floor = j["objects"][0], fish = j["objects"][1];
  fish["placement"]["raster"] = {80, 80};
  j["objects"] = json::array({floor, fish});
  return j;
}

bool exists(const std::string& p) {
  struct stat st{};
  return ::stat(p.c_str(), &st) == 0;
}

const json& row_of(const json& summary, const std::string& cam) { return summary["cameras"][cam]; }

}  // namespace

TEST_CASE("compare: the focus sweep restores a moving object at its in-focus time, and --register finds that shift", "[compare][slow_sanitized]") {
  const std::string dir = test::temp_dir("compare_small");
  study::CompareOptions o;
  o.cameras = {"normal", "disc", "bowl"};
  o.spp = 64;
  o.crop = 8;
  o.psf_check = false;
  o.contact_sheet = false;
  o.focus_object = "yellow_fish";
  study::CompareResult r = study::run_compare_json(small_fish(), kFish, {}, dir, o);
  const json& s = r.summary;
  // The dictionary's prediction: m · s/w = 50 px/s · (-0.2 s) = -10 px along x.
  const json& fish = s["objects"][1];
  CHECK(fish["in_focus_shift"][0].get<double>() == Approx(-10).margin(1e-3));
  CHECK(fish["in_focus_shift"][1].get<double>() == Approx(0).margin(1e-6));
  // Every focus-sweep deconvolution beats its own blurred input clearly, over the frame and on the
  // fish (at 64 spp the MC noise is ~1e-2, ten times the paper's sensor noise, so the margin is
  // smaller than at full size: 1.5 dB is several times what the noise seeds move it by).
  for (const char* cam : {"disc", "bowl"}) {
    const json& c = row_of(s, cam);
    INFO(cam);
    CHECK(c["scores"]["frame"]["psnr"].get<double>() > c["blurred_scores"]["frame"]["psnr"].get<double>() + 1.5);
    CHECK(c["scores"]["yellow_fish"]["psnr"].get<double>() > c["blurred_scores"]["yellow_fish"]["psnr"].get<double>() + 1.5);
  }
  // The paper's ordering (Fig. 7 at |m| = M/2; Fig. 10): the bowl restores the fast fish better
  // than the disc, and with it the frame (measured 17.6 vs 14.8 dB and 20.8 vs 18.4 dB).
  const json& disc = row_of(s, "disc")["scores"];
  const json& bowl = row_of(s, "bowl")["scores"];
  CHECK(bowl["yellow_fish"]["psnr"].get<double>() > disc["yellow_fish"]["psnr"].get<double>() + 1.0);
  CHECK(bowl["frame"]["psnr"].get<double>() > disc["frame"]["psnr"].get<double>() + 1.0);
  // Scoring the fish at t = 0 instead of at its in-focus place costs the focus sweeps dearly: the
  // shift is physics, not noise. Measured by registration, which must land on the prediction.
  o.register_shifts = true;
  study::CompareResult reg = study::run_compare_json(small_fish(), kFish, {}, dir, o);
  for (const char* cam : {"disc", "bowl"}) {
    INFO(cam);
    const json& c = row_of(reg.summary, cam);
    CHECK(c["reused"].get<bool>());  // same scene, spp and seed: the renders were reused
    const json& sh = c["scores"]["yellow_fish"]["shift"];
    // Tail clipping moves the sharpest instant slightly towards the exposure centre: within 1 px.
    CHECK(sh[0].get<double>() == Approx(-10).margin(1.0));
    CHECK(sh[1].get<double>() == Approx(0).margin(0.5));
  }
  // The normal camera focused on the fish: motion blur is symmetric about t = 0, no shift.
  const json& n = row_of(reg.summary, "normal")["scores"]["yellow_fish"]["shift"];
  CHECK(std::abs(n[0].get<double>()) < 1.0);
  CHECK(std::abs(n[1].get<double>()) < 0.5);

  // The files of docs/compare.md.
  for (const char* f : {"metrics.csv", "summary.json", "ground_truth.exr", "blurred_bowl.exr", "noisy_bowl.exr",
                        "deconvolved_bowl.exr", "psf_bowl.exr", "psf_normal.exr"})
    CHECK(exists(dir + "/" + f));
  std::ifstream csv(dir + "/metrics.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header == "camera,region,psnr,ssim,shift_x,shift_y");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  CHECK(lines == 3 * 3);  // three cameras x (frame, floor, yellow_fish)
}

TEST_CASE("compare: a rendered point source matches the analytic PSF the deconvolution uses", "[compare][slow_sanitized]") {
  // 12 px source, 2048 spp on a 77² film: the MC level of L1 is ~0.027 and of the centroid
  // ~0.01 px, and the measured L1 sits at that level (0.026-0.030). A bug of the kind the check is
  // for is far larger: the disc's PSF taken for the bowl's differs by L1 = 0.17 (computed below),
  // four times the bound, and a half-pixel offset between film and PSF grid moves the centroid by
  // 0.5 px, ten times it. (The normal camera's L1, 0.0017 against an MC level of 0.0004, is the
  // 16 x 16 sub-sampled footprint of the source's edge: under the additive 0.005.)
  json j = small_fish();
  auto base = load_scene_json(j, kFish, {});
  study::PsfCheckOptions po;
  po.spp = 2048;
  po.diameter_px = 12;
  std::map<std::string, study::PsfCheck> checks;
  for (const char* cam : {"disc", "bowl", "normal"}) {
    auto scene = load_scene_json(study::camera_scene_json(*base, cam, study::sweep_centre_depth(*base)), kFish, {});
    PsfParams p = psf_params_from_scene(*scene, std::nullopt);
    if (std::string(cam) == "normal") p.m = Vec2{0, 0};
    study::PsfCheck c = study::check_psf(*scene, p, po);
    INFO(cam << ": L1 " << c.l1 << " (MC " << c.l1_mc << "), centroid " << c.centroid[0] << ", " << c.centroid[1]
              << " (MC " << c.centroid_mc << ")");
    CHECK(c.l1 < 1.3 * c.l1_mc + 0.005);
    CHECK(std::hypot(c.centroid[0], c.centroid[1]) < 3 * c.centroid_mc + 0.05);
    checks[cam] = c;
  }
  double l1_disc_bowl = 0;
  for (size_t i = 0; i < checks["disc"].analytic.size(); ++i)
    l1_disc_bowl += std::abs(checks["disc"].analytic.px[i] - checks["bowl"].analytic.px[i]);
  INFO("L1(disc PSF, bowl PSF) = " << l1_disc_bowl);
  CHECK(l1_disc_bowl > 3 * (1.3 * checks["bowl"].l1_mc + 0.005));  // the check can tell them apart
}

TEST_CASE("compare: variant cameras keep the film mapping, the ground truth is frozen at t = 0", "[compare]") {
  auto base = load_scene_json(small_fish(), kFish, {});
  const double zc = study::sweep_centre_depth(*base);
  CHECK(zc == Approx(1 / 1.5).epsilon(1e-5));
  auto normal = load_scene_json(study::camera_scene_json(*base, "normal", study::object_depth(*base, "yellow_fish")), kFish, {});
  auto truth = load_scene_json(study::ground_truth_json(*base), kFish, {});
  // Same A and pixel scale; the thin lens does not sweep.
  auto d0 = *base->camera->dictionary(), dn = *normal->camera->dictionary();
  CHECK(dn.A == Approx(d0.A).epsilon(1e-5));
  CHECK(dn.pixel_scale == Approx(d0.pixel_scale).epsilon(1e-6));
  CHECK(dn.w == 0);
  CHECK(truth->camera->pixel_scale() == Approx(d0.pixel_scale).epsilon(1e-6));
  // Each object where the focus sweep put it: the same centre and velocity for the thin lens, and
  // the same centre, at rest, for the pinhole.
  for (size_t i = 0; i < base->objects.size(); ++i) {
    ObjectAtCentre a = object_at_exposure_centre(*base, base->objects[i]);
    ObjectAtCentre b = object_at_exposure_centre(*normal, normal->objects[i]);
    ObjectAtCentre c = object_at_exposure_centre(*truth, truth->objects[i]);
    for (int k = 0; k < 3; ++k) {
      CHECK((&b.position.x)[k] == Approx((&a.position.x)[k]).margin(1e-6));
      CHECK((&b.velocity.x)[k] == Approx((&a.velocity.x)[k]).margin(1e-6));
      CHECK((&c.position.x)[k] == Approx((&a.position.x)[k]).margin(1e-6));
    }
    CHECK(truth->objects[i].motion.is_static());
  }
  // The normal camera's focus object is at slope 0 for it.
  ObjectAtCentre f = object_at_exposure_centre(*normal, normal->objects[1]);
  CHECK(normal->camera->point_dictionary(f.position, f.velocity)->s == Approx(0).margin(1e-5));
}

TEST_CASE("compare: bad input exits 2 with one line and leaves no output folder", "[compare]") {
  const std::string parent = test::temp_dir("compare_bad");
  const std::string out = parent + "/out";
  const std::string fish = "scenes/fish/fish.json";
  struct Case {
    std::string args, expect;
  } cases[] = {
      {fish + " --cameras disc,fisheye", "unknown camera \"fisheye\""},
      {fish + " --cameras disc,disc", "named twice"},
      {fish + " --focus-object shark", "no object named \"shark\""},
      {fish + " --spp 3", "even"},
      {"scenes/cornell.json", "focus_sweep"},
      {fish + " --set camera.bokeh.type=bowl --set camera.focus_far=0.4", "camera"},
  };
  for (const Case& c : cases) {
    auto r = test::run_sweep_bounded("compare " + c.args + " -o " + out + " --quiet");
    INFO(c.args << " -> " << r.err);
    CHECK_FALSE(r.timed_out);  // a bad input fails fast, under kHostileMiB of address space
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(exists(out));
  }
}

TEST_CASE("info: warns on stderr for an object outside the sweep's depth or motion range", "[compare]") {
  auto r = test::run_sweep("info scenes/fish/fish.json --set objects[1].placement.s=0.7 --set 'objects[2].placement.m=[60,0]'");
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("yellow_fish: s = 0.7") != std::string::npos);
  CHECK(r.err.find("blue_fish: |m| = 60") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 2);
  auto ok = test::run_sweep("info scenes/fish/fish.json");
  CHECK(ok.exit_code == 0);
  CHECK(ok.err.empty());
}

TEST_CASE("compare: the fish scene at full size reproduces the paper's Fig. 10 ordering", "[compare][heavy]") {
  // scenes/fish/fish.json as bundled (512², the scene's spp), the normal camera focused on the
  // yellow fish as in the paper. Claims of issue #11: the bowl beats the disc on the fastest fish
  // and on the frame, the focus sweeps beat the normal camera on the fish it does not focus on,
  // and every focus-sweep deconvolution beats its blurred input by a clear margin (3 dB).
  const std::string dir = test::temp_dir("compare_fish_full");
  study::CompareOptions o;
  o.focus_object = "yellow_fish";
  study::CompareResult r = study::run_compare(kFish, {}, dir, o);
  const json& c = r.summary["cameras"];
  auto psnr = [&](const char* cam, const char* region) { return c[cam]["scores"][region]["psnr"].get<double>(); };
  CHECK(psnr("bowl", "yellow_fish") > psnr("disc", "yellow_fish") + 1.0);
  CHECK(psnr("bowl", "frame") > psnr("disc", "frame"));
  for (const char* cam : {"disc", "bowl", "clipped_bowl"}) {
    INFO(cam);
    for (const char* fish : {"blue_fish", "red_fish"}) CHECK(psnr(cam, fish) > psnr("normal", fish) + 3.0);
    CHECK(psnr(cam, "frame") > c[cam]["blurred_scores"]["frame"]["psnr"].get<double>() + 3.0);
  }
}
