#include "study/compare.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "camera/psf_from_scene.h"
#include "post/deconvolve.h"
#include "post/noise.h"
#include "renderer/api.h"
#include "renderer/error.h"
#include "renderer/image_io.h"
#include "renderer/input_file.h"
#include "study/compare_scenes.h"
#include "study/contact_sheet.h"
#include "study/psf_check.h"
#include "study/region_scores.h"

namespace sweep::study {
namespace {

using post::Plane;

struct CameraRun {
  std::string name;
  std::unique_ptr<Scene> scene;
  PsfParams psf;
  double eta = 1;
  bool sweep = true;
  std::string psf_kind;
};

Image rgb_only(const Image& in) {
  Image out(in.width, in.height, {"R", "G", "B"});
  out.metadata = in.metadata;
  for (int c = 0; c < 3; ++c) out.set_plane(c, in.plane(in.channel_index(out.channels[c])));
  return out;
}

// The key that says a render in OUTDIR is this render: scene hash, spp, seed.
std::string render_key(const Scene& s, int spp, uint64_t seed) {
  return s.hash + "/" + std::to_string(spp) + "/" + std::to_string(seed);
}

struct Rendered {
  Image image;
  double mc_noise = 0, cpu_seconds = 0;
  bool reused = false;
};

// Two renders at spp/2 (seeds seed, seed + 1), averaged; or the file in OUTDIR if its key matches.
Rendered render_pair(const Scene& scene, int spp, uint64_t seed, int threads, const std::string& path, bool rgb) {
  const std::string key = render_key(scene, spp, seed);
  struct stat st{};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
    try {
      Image old = read_image(path);
      if (old.metadata.value("sweep:compare.key", "") == key)
        return {old, old.metadata.value("sweep:compare.mc_noise", 0.0), 0, true};
    } catch (const std::exception&) {
      // An unreadable leftover is rendered anew and replaced.
    }
  }
  RenderResult half[2];
  for (int k = 0; k < 2; ++k) {
    RenderOptions ro;
    ro.spp = spp / 2;
    ro.seed = seed + uint64_t(k);
    ro.threads = threads;
    half[k] = render_image(scene, ro);
  }
  Rendered out;
  out.image = rgb ? rgb_only(half[0].image) : half[0].image;
  Image second = rgb ? rgb_only(half[1].image) : half[1].image;
  double se = 0;
  size_t n = 0;
  const int ch = std::min(3, out.image.nchannels());
  for (int y = 0; y < out.image.height; ++y)
    for (int x = 0; x < out.image.width; ++x)
      for (int c = 0; c < out.image.nchannels(); ++c) {
        float a = out.image.at(x, y, c), b = second.at(x, y, c);
        if (c < ch) se += 0.25 * double(a - b) * double(a - b), ++n;
        // objectId and Z are averaged like the beauty pass, so an unmixed pixel stays unmixed.
        out.image.at(x, y, c) = 0.5f * (a + b);
      }
  out.mc_noise = std::sqrt(se / double(n));
  out.cpu_seconds = half[0].cpu_seconds + half[1].cpu_seconds;
  out.image.metadata["sweep:spp"] = spp;
  out.image.metadata["sweep:seed"] = double(seed);
  out.image.metadata["sweep:compare.seeds"] = std::to_string(seed) + "," + std::to_string(seed + 1);
  out.image.metadata["sweep:compare.key"] = key;
  out.image.metadata["sweep:compare.mc_noise"] = out.mc_noise;
  write_exr(path, out.image);
  return out;
}

json score_json(const Score& s) {
  json j = {{"psnr", std::isfinite(s.psnr) ? json(s.psnr) : json(nullptr)}, {"ssim", s.ssim}};
  j["shift"] = {s.shift.dx, s.shift.dy};
  return j;
}

void make_directory(const std::string& dir) {
  std::string path;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') path = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    path += part + "/";
    if (::mkdir(path.c_str(), 0777) != 0 && errno != EEXIST)
      throw InputError(dir + ": cannot create the output folder: " + std::strerror(errno));
  }
  struct stat st{};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw InputError(dir + ": not a folder");
}


}  // namespace

namespace {
CompareResult compare_loaded(std::unique_ptr<Scene> base, const std::string& scene_file, const std::vector<std::string>& overrides,
                             const std::string& outdir, const CompareOptions& opts);
}

CompareResult run_compare(const std::string& scene_file, const std::vector<std::string>& overrides,
                          const std::string& outdir, const CompareOptions& opts) {
  return compare_loaded(load_scene(scene_file, overrides), scene_file, overrides, outdir, opts);
}

CompareResult run_compare_json(json scene, const std::string& file_for_messages, const std::vector<std::string>& overrides,
                               const std::string& outdir, const CompareOptions& opts) {
  return compare_loaded(load_scene_json(std::move(scene), file_for_messages, overrides), file_for_messages, overrides,
                        outdir, opts);
}

namespace {
CompareResult compare_loaded(std::unique_ptr<Scene> base, const std::string& scene_file, const std::vector<std::string>& overrides,
                             const std::string& outdir, const CompareOptions& opts) {
  auto say = [&](const std::string& s) {
    if (opts.progress) opts.progress(s);
  };
  const auto t_start = std::chrono::steady_clock::now();
  // ---- Everything that can fail on input, before anything is written.
  require_focus_sweep(*base);
  if (opts.cameras.empty()) throw InputError("--cameras: no camera given");
  {
    std::set<std::string> seen;
    for (auto& c : opts.cameras) {
      if (!seen.insert(c).second) throw InputError("--cameras: \"" + c + "\" named twice");
      if (c != kNormalCamera && !BokehRegistry::instance().find(c))
        throw InputError("--cameras: unknown camera \"" + c + "\" (normal or a bokeh: " +
                         BokehRegistry::instance().joined_names() + ")");
    }
  }
  const int spp = opts.spp > 0 ? opts.spp : base->spp;
  if (spp < 2 || spp % 2) throw InputError("--spp: expected an even count >= 2 (two seeds of spp/2), got " + std::to_string(spp));
  const uint64_t seed = opts.seed.value_or(base->seed);
  if (!(opts.noise_sigma >= 0) || !std::isfinite(opts.noise_sigma)) throw InputError("--noise-sigma: expected a number >= 0");
  if (opts.poisson_photons && !(*opts.poisson_photons > 0 && std::isfinite(*opts.poisson_photons)))
    throw InputError("--poisson: expected a photon count > 0");
  if (opts.crop < 0 || 2 * opts.crop + 11 > std::min(base->film.width, base->film.height))
    throw InputError("--crop: " + std::to_string(opts.crop) + " px leaves less than an 11x11 window of the film");
  double focus_depth = sweep_centre_depth(*base);
  if (opts.focus_object) focus_depth = object_depth(*base, *opts.focus_object);

  const CameraDictionary dict = *base->camera->dictionary();
  std::vector<CameraRun> cams;
  for (auto& name : opts.cameras) {
    CameraRun c;
    c.name = name;
    c.sweep = name != kNormalCamera;
    try {
      c.scene = load_scene_json(camera_scene_json(*base, name, focus_depth), base->file, {});
    } catch (const InputError& e) {
      throw InputError("--cameras " + name + ": " + e.what());
    }
    if (c.sweep) {
      c.psf = psf_params_from_scene(*c.scene, std::nullopt);
      c.psf_kind = "centre PSF (s = 0, m = 0)";
    } else {
      c.psf = psf_params_from_scene(*c.scene, opts.focus_object);
      c.psf.m = Vec2{0, 0};
      c.psf_kind = opts.focus_object ? "PSF of " + *opts.focus_object + " at rest" : "PSF at the focus distance (the sweep centre)";
    }
    c.eta = c.psf.bokeh->efficiency();
    cams.push_back(std::move(c));
  }
  auto truth_scene = load_scene_json(ground_truth_json(*base), base->file, {});
  auto truth_focus_scene = load_scene_json(ground_truth_json(*base, true), base->file, {});
  std::vector<std::string> object_names;
  for (auto& o : base->objects) object_names.push_back(o.name);

  // ---- The per-object dictionary, for the summary and the expected shifts.
  json objects = json::array();
  std::vector<post::Shift> in_focus_shift;
  for (auto& o : base->objects) {
    ObjectAtCentre c = object_at_exposure_centre(*base, o);
    auto pd = base->camera->point_dictionary(c.position, c.velocity);
    json oj = {{"name", o.name}, {"depth", base->camera->world_to_camera().point(c.position).z}};
    post::Shift sh;
    if (pd && pd->in_front) {
      oj["s"] = pd->s;
      oj["m"] = {pd->m[0], pd->m[1]};
      if (pd->in_focus_time) {
        double t = std::clamp(*pd->in_focus_time, -0.5 * dict.T, 0.5 * dict.T);
        oj["in_focus_time"] = *pd->in_focus_time;
        sh = {pd->m[0] * t, pd->m[1] * t};
      }
    }
    oj["in_focus_shift"] = {sh.dx, sh.dy};
    in_focus_shift.push_back(sh);
    objects.push_back(oj);
  }

  make_directory(outdir);
  const std::string dir = outdir + "/";
  json summary = {{"scene", scene_file}, {"scene_hash", base->hash}, {"overrides", overrides},
                  {"dictionary", dictionary_json(dict)}, {"objects", objects}, {"spp", spp}, {"seed", double(seed)},
                  {"film", {base->film.width, base->film.height}},
                  {"noise", {{"gaussian_sigma", opts.noise_sigma}, {"seed", double(opts.noise_seed)}}},
                  {"deconvolution", {{"method", "wiener"}, {"prior", "powerlaw"}, {"boundary", "taper"}}},
                  {"scores", {{"crop", opts.crop}, {"range", "[0, 1], the assessed image clamped"},
                              {"registered", opts.register_shifts}}}};
  if (opts.poisson_photons) summary["noise"]["poisson_photons"] = *opts.poisson_photons;

  // ---- Ground truth: at t = 0 (the reference of the blurred images and the normal camera) and
  // with every object at its in-focus time (the reference of the focus sweeps' deconvolutions).
  // A pinhole converges fast (the pixel integral alone): 256 spp leave ~1e-4 of noise.
  const int truth_spp = std::min(spp, 256);
  say("ground truth: pinhole, objects frozen at t = 0, " + std::to_string(truth_spp) + " spp");
  Rendered truth = render_pair(*truth_scene, truth_spp, seed, opts.threads, dir + "ground_truth.exr", false);
  say("ground truth: pinhole, objects frozen at their in-focus times, " + std::to_string(truth_spp) + " spp");
  Rendered truth_f = render_pair(*truth_focus_scene, truth_spp, seed, opts.threads, dir + "ground_truth_in_focus.exr", false);
  summary["ground_truth"] = {{"spp", truth_spp}, {"mc_noise", truth.mc_noise}, {"cpu_seconds", truth.cpu_seconds + truth_f.cpu_seconds},
                             {"reused", truth.reused && truth_f.reused}};
  const Image truth_rgb = rgb_only(truth.image), truth_f_rgb = rgb_only(truth_f.image);
  const std::vector<Region> regions = score_regions(truth.image, object_names, opts.crop);
  const std::vector<Region> regions_f = score_regions(truth_f.image, object_names, opts.crop);

  // The object of the contact sheet's crops: the focus object, else the fastest.
  std::string focus = opts.focus_object.value_or("");
  if (focus.empty()) {
    double best = -1;
    for (auto& oj : objects)
      if (oj.contains("m")) {
        double v = std::hypot(oj["m"][0].get<double>(), oj["m"][1].get<double>());
        if (v > best) best = v, focus = oj["name"];
      }
  }
  int focus_region = -1, focus_index = -1;
  for (size_t r = 1; r < regions.size(); ++r)
    if (regions[r].name == focus) focus_region = int(r);
  for (size_t k = 0; k < object_names.size(); ++k)
    if (object_names[k] == focus) focus_index = int(k);

  CompareResult result;
  std::vector<ContactColumn> columns;
  for (size_t i = 0; i < cams.size(); ++i) {
    CameraRun& c = cams[i];
    const std::string tag = c.name + " (" + std::to_string(i + 1) + "/" + std::to_string(cams.size()) + ")";
    json cj = {{"eta", c.eta}, {"psf", {{"kind", c.psf_kind}, {"A", c.psf.A}, {"w", c.psf.w}, {"T", c.psf.T},
                                        {"s", c.psf.s}, {"m", {c.psf.m.x, c.psf.m.y}}}}};
    say("render " + tag + ": " + std::to_string(spp) + " spp");
    Rendered blurred = render_pair(*c.scene, spp, seed, opts.threads, dir + "blurred_" + c.name + ".exr", true);
    cj["mc_noise"] = blurred.mc_noise;
    cj["mc_noise_normalised"] = blurred.mc_noise / c.eta;
    cj["cpu_seconds"] = {{"render", blurred.cpu_seconds}};
    cj["reused"] = blurred.reused;

    say("psf " + tag + ": " + c.psf_kind);
    Image psf_img = render_psf(c.psf);
    write_exr(dir + "psf_" + c.name + ".exr", psf_img);
    Plane psf(psf_img.width, psf_img.height, psf_img.plane(0));
    if (opts.psf_check) {
      say("psf check " + tag + ": point source, " + std::to_string(opts.psf_check_spp) + " spp");
      PsfCheckOptions po;
      po.spp = opts.psf_check_spp, po.seed = seed, po.threads = opts.threads, po.diameter_px = opts.psf_check_source_px;
      PsfCheck pc = check_psf(*c.scene, c.psf, po);
      cj["psf_check"] = {{"size", pc.size}, {"spp", opts.psf_check_spp}, {"l1", pc.l1}, {"l1_mc", pc.l1_mc},
                         {"centroid_shift", {pc.centroid[0], pc.centroid[1]}}, {"centroid_mc", pc.centroid_mc},
                         {"source_diameter_px", po.diameter_px}};
      cj["cpu_seconds"]["psf_check"] = pc.cpu_seconds;
    }

    say("noise and deconvolution " + tag);
    Image noisy = blurred.image;
    post::NoiseParams np;
    np.gaussian_sigma = opts.noise_sigma, np.poisson_photons = opts.poisson_photons, np.seed = opts.noise_seed;
    add_noise(noisy, np);
    double mean = 0;
    for (float v : blurred.image.data) mean += v;
    mean /= double(blurred.image.data.size());
    for (float& v : noisy.data) v = float(v / c.eta);  // exposure normalisation
    noisy.metadata["sweep:compare.exposure_scale"] = 1.0 / c.eta;
    write_exr(dir + "noisy_" + c.name + ".exr", noisy);
    double var = opts.noise_sigma * opts.noise_sigma + blurred.mc_noise * blurred.mc_noise;
    if (opts.poisson_photons) var += std::max(0.0, mean) / *opts.poisson_photons;
    post::DeconvolveOptions d;
    d.method = post::DeconvMethod::Wiener;
    d.boundary = post::Boundary::Taper;
    d.wiener.prior = post::PriorKind::PowerLaw;
    d.wiener.noise_sigma = std::sqrt(var) / c.eta;
    cj["deconvolution_sigma"] = *d.wiener.noise_sigma;
    Image deconv = post::deconvolve_image(noisy, psf, d);
    write_exr(dir + "deconvolved_" + c.name + ".exr", deconv);

    say("scores " + tag);
    // A focus sweep against the in-focus truth, the normal camera against t = 0 (docs/compare.md).
    const Image& ref = c.sweep ? truth_f_rgb : truth_rgb;
    const std::vector<Region>& regs = c.sweep ? regions_f : regions;
    json scores = json::object(), blurred_scores = json::object();
    ContactColumn col{c.name, noisy, deconv, 0, {}, &ref};
    if (c.sweep && focus_index >= 0) col.crop_shift = in_focus_shift[focus_index];
    // The search window of --register: the largest shift an exposure can make, and more.
    const double search = 0.5 * dict.M_bowl * dict.T + 4;
    for (const Region& reg : regs) {
      post::Shift expect;  // where the truth used sits relative to ground_truth.exr
      for (size_t k = 0; k < object_names.size(); ++k)
        if (c.sweep && object_names[k] == reg.name) expect = in_focus_shift[k];
      post::Shift residual = opts.register_shifts ? register_region(deconv, ref, reg, search) : post::Shift{};
      Score sc = score_region(deconv, ref, reg, residual);
      const double sx = expect.dx + residual.dx, sy = expect.dy + residual.dy;
      result.rows.push_back({c.name, reg.name, sc.psnr, sc.ssim, sx, sy});
      scores[reg.name] = score_json(sc);
      scores[reg.name]["shift"] = {sx, sy};
      if (opts.register_shifts) scores[reg.name]["registered_residual"] = {residual.dx, residual.dy};
      if (reg.name == "frame") col.psnr = sc.psnr;
    }
    for (const Region& reg : regions) blurred_scores[reg.name] = score_json(score_region(noisy, truth_rgb, reg));
    cj["scores"] = scores;
    cj["blurred_scores"] = blurred_scores;
    summary["cameras"][c.name] = cj;
    columns.push_back(std::move(col));
  }

  // ---- Tables and the contact sheet.
  std::ostringstream csv;
  csv.precision(6);
  csv << "camera,region,psnr,ssim,shift_x,shift_y\n";
  // Region names are object names, which may hold a comma, a quote or a newline: quoted as RFC 4180 has it.
  auto field = [](const std::string& v) {
    if (v.find_first_of(",\"\r\n") == std::string::npos) return v;
    std::string q = "\"";
    for (char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (auto& r : result.rows)
    csv << field(r.camera) << "," << field(r.region) << "," << std::fixed << std::setprecision(4) << r.psnr << "," << r.ssim << ","
        << r.shift_x << "," << r.shift_y << "\n";
  write_text_file(dir + "metrics.csv", csv.str());
  if (opts.contact_sheet) {
    say("contact sheet");
    write_contact_sheet(dir + "contact.png", truth_rgb, columns, focus_region >= 0 ? &regions[focus_region] : nullptr);
    summary["contact_sheet"] = {{"crop_object", focus_region >= 0 ? json(focus) : json(nullptr)}};
  }
  summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  result.summary = summary;
  write_text_file(dir + "summary.json", summary.dump(2) + "\n");
  return result;
}
}  // namespace

}  // namespace sweep::study
