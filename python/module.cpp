// `import sweep`: the Python module over libsweep.so, a thin layer like cli/ (python/README.md).
// Every function calls the same library functions with the same defaults as the CLI command it
// mirrors (cli/cmd_*.cpp), so the numbers are the CLI's bit for bit. Bad input (sweep::InputError)
// is ValueError, or sweep.SceneError (a ValueError with .file and .path) from load_scene; images
// are float32 H x W x C arrays that view the pixels of an Image object without a copy.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <future>
#include <mutex>
#include <optional>
#include <regex>

#include "camera/focus_sweep_psf.h"
#include "camera/mtf_analysis.h"
#include "camera/mtf_figures.h"
#include "camera/psf_from_scene.h"
#include "post/boundary.h"
#include "post/convolve.h"
#include "post/deconvolve.h"
#include "post/fft.h"
#include "post/metrics.h"
#include "post/noise.h"
#include "post/registration.h"
#include "renderer/api.h"
#include "renderer/base/bokeh.h"
#include "renderer/error.h"
#include "renderer/image_io.h"
#include "renderer/text_numbers.h"

namespace py = pybind11;
using nlohmann::json;

namespace sweep::python {
namespace {

constexpr long long kMaxThreads = 256;      // as the CLI (cli/command.h)
constexpr long long kMaxSeed = 1LL << 53;   // seeds go into EXR headers as doubles

// --- JSON <-> Python, through the json module: the text nlohmann dumps is exact (round-trip
// doubles), so a dict holds the numbers the CLI prints.
py::object to_py(const json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
json from_py(py::handle o, const std::string& what) {
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(o, py::arg("allow_nan") = false).cast<std::string>();
  } catch (py::error_already_set& e) {
    throw py::value_error(what + ": not JSON-serialisable: " + std::string(py::str(e.value())));
  }
  return json::parse(text);
}

// Header attributes as values: the writer stores a JSON object or array as its text (image_io.h),
// so such text is given back parsed (sweep:camera, sweep:scene, sweep:objects ...) and writes
// back byte for byte.
json metadata_values(const json& md) {
  json out = md;
  for (auto& [k, v] : out.items()) {
    if (!v.is_string()) continue;
    const std::string& t = v.get_ref<const std::string&>();
    if (t.empty() || (t[0] != '{' && t[0] != '[')) continue;
    json parsed = json::parse(t, nullptr, false);
    if (!parsed.is_discarded() && parsed.dump() == t) v = std::move(parsed);
  }
  return out;
}

// --- Images -------------------------------------------------------------------------------------
struct PyImage {
  Image img;
  bool half = false;        // the scene's EXR pixel type (renders)
  bool has_beauty = true;   // whether a render has R, G, B worth a preview
};

std::vector<std::string> default_channels(int c) {
  if (c == 1) return {"Y"};
  if (c == 3) return {"R", "G", "B"};
  if (c == 4) return {"R", "G", "B", "A"};
  std::vector<std::string> out;
  for (int i = 0; i < c; ++i) {
    std::string name = "C";  // appended, not "C" + string: GCC 12's -Wrestrict misfires on that (PR 105329)
    name += std::to_string(i);
    out.push_back(name);
  }
  return out;
}

py::array_t<float> view(py::object self) {
  PyImage& p = self.cast<PyImage&>();
  const ssize_t c = p.img.nchannels(), w = p.img.width, h = p.img.height;
  const ssize_t f = sizeof(float);
  return py::array_t<float>({h, w, c}, {w * c * f, c * f, f}, p.img.data.data(), self);
}

// Channel 0 of a one-channel Image as an H x W view (a PSF).
py::array_t<float> view2d(py::object self) {
  PyImage& p = self.cast<PyImage&>();
  const ssize_t w = p.img.width, h = p.img.height, f = sizeof(float);
  return py::array_t<float>({h, w}, {w * f, f}, p.img.data.data(), self);
}

// An H x W or H x W x C array (anything numpy converts to float32) as an Image.
Image image_from_array(py::handle obj, std::optional<std::vector<std::string>> channels) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw py::value_error("expected an image array (H x W or H x W x C numbers)");
  if (a.ndim() != 2 && a.ndim() != 3) throw py::value_error("expected an H x W or H x W x C array, got " + std::to_string(a.ndim()) + " dimensions");
  const int h = int(a.shape(0)), w = int(a.shape(1)), c = a.ndim() == 3 ? int(a.shape(2)) : 1;
  if (h < 1 || w < 1 || c < 1) throw py::value_error("empty image array");
  std::vector<std::string> ch = channels ? *channels : default_channels(c);
  if (int(ch.size()) != c)
    throw py::value_error("channels: " + std::to_string(ch.size()) + " names for " + std::to_string(c) + " channels");
  // An EXR holds a channel name once: ["R", "R"] would write and read back as one channel.
  for (size_t i = 0; i < ch.size(); ++i) {
    if (ch[i].empty() || ch[i].find('\0') != std::string::npos) throw py::value_error("channels: a name is empty or holds a NUL");
    if (std::find(ch.begin(), ch.begin() + long(i), ch[i]) != ch.begin() + long(i)) throw py::value_error("channels: \"" + ch[i] + "\" named twice");
  }
  Image img(w, h, ch);
  std::copy(a.data(), a.data() + img.data.size(), img.data.begin());
  return img;
}

// An Image from an Image object (copied, with its metadata) or an array.
Image as_image(py::handle obj) {
  if (py::isinstance<PyImage>(obj)) return obj.cast<PyImage&>().img;
  return image_from_array(obj, std::nullopt);
}

// Header metadata: a dict whose keys are EXR attribute names (C strings: "a\0b" would be stored as "a").
void require_metadata_dict(const json& j) {
  if (!j.is_object()) throw py::value_error("metadata: expected a dict");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key().empty() || it.key().find('\0') != std::string::npos) throw py::value_error("metadata: a key is empty or holds a NUL");
}

// as_image for the post functions, which refuse a NaN or infinite value as the CLI does for its
// input files (one NaN spreads through every FFT); their results go through the core's
// require_finite_result (an InputError, raised as ValueError).
Image finite_image(py::handle obj, const std::string& name) {
  Image img = as_image(obj);
  if (std::string bad = first_nonfinite_pixel(img); !bad.empty()) throw py::value_error(name + ": " + bad);
  return img;
}

// A result shaped like the input: an Image object for an Image, an array (same dimensions) for an array.
py::object like_input(py::handle input, Image img) {
  auto p = std::make_unique<PyImage>();
  bool was_image = py::isinstance<PyImage>(input);
  if (was_image) {
    p->half = input.cast<PyImage&>().half;
    p->has_beauty = input.cast<PyImage&>().has_beauty;
  }
  int nch = img.nchannels();
  p->img = std::move(img);
  py::object o = py::cast(std::move(p));
  if (was_image) return o;
  if (py::array::ensure(input).ndim() == 2 && nch == 1) return view2d(o);
  return view(o);
}

// A PSF as the library reads one (post/psf.h read_psf): channel Y or the only channel, finite,
// positive sum, values used as given.
post::Plane psf_plane(py::handle obj) {
  Image img;
  if (py::isinstance<PyImage>(obj)) {
    img = obj.cast<PyImage&>().img;
  } else {
    auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || a.ndim() != 2) throw py::value_error("psf: expected a 2-D array (H x W) or a one-channel Image");
    img = image_from_array(a, std::vector<std::string>{"Y"});
  }
  int c = img.channel_index("Y");
  if (c < 0 && img.nchannels() == 1) c = 0;
  if (c < 0) throw py::value_error("psf: needs a channel \"Y\" or exactly one channel");
  post::Plane p(img.width, img.height, img.plane(c));
  double sum = 0;
  for (float v : p.px) {
    if (!std::isfinite(v)) throw py::value_error("psf: holds a non-finite value");
    sum += v;
  }
  if (!(sum > 0)) throw py::value_error("psf: sums to " + std::to_string(sum) + ", expected a positive (unit) sum");
  return p;
}

py::object new_image(Image img) {
  auto p = std::make_unique<PyImage>();
  p->img = std::move(img);
  return py::cast(std::move(p));
}

double finite(const char* name, double v) {
  if (!std::isfinite(v)) throw py::value_error(std::string(name) + ": expected a finite number");
  return v;
}
double finite_nonnegative(const char* name, double v) {
  if (!std::isfinite(v) || v < 0) throw py::value_error(std::string(name) + ": expected a finite number >= 0");
  return v;
}
double finite_positive(const char* name, double v) {
  if (!std::isfinite(v) || v <= 0) throw py::value_error(std::string(name) + ": expected a finite number > 0");
  return v;
}
int count_in(const char* name, long long v, long long lo, long long hi) {
  if (v < lo || v > hi)
    throw py::value_error(std::string(name) + ": " + std::to_string(v) + " not in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(v);
}
std::pair<int, int> size_arg(py::handle size) {
  std::string text;
  if (py::isinstance<py::int_>(size)) text = std::to_string(size.cast<long long>());
  else if (py::isinstance<py::str>(size)) text = size.cast<std::string>();
  else {
    auto wh = size.cast<std::vector<long long>>();
    if (wh.size() != 2) throw py::value_error("size: expected N, (W, H) or \"WxH\"");
    text = std::to_string(wh[0]) + "x" + std::to_string(wh[1]);
  }
  return parse_size("size", text);
}

// --- Scenes ---------------------------------------------------------------------------------------
struct PyScene {
  std::shared_ptr<Scene> scene;
};

py::handle g_scene_error;  // sweep.SceneError (a reference held for the process's life)

// "file: json.path: message" (error.h located()) split into its parts; the JSON path only where
// the text before the next ": " looks like one.
[[noreturn]] void raise_scene_error(const std::string& raw, const std::string& file) {
  // A message may quote a file's raw bytes, which are not always UTF-8 (Python's str must be).
  const std::string msg = printable_line(raw), shown_file = printable_line(file);
  std::string rest = msg;
  py::object f = py::none(), path = py::none();
  if (!file.empty() && rest.rfind(shown_file + ": ", 0) == 0) {
    f = py::str(file);
    rest = rest.substr(shown_file.size() + 2);
  }
  static const std::regex json_path(R"(^[A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\]|\.[A-Za-z0-9_]+)*$)");
  size_t colon = rest.find(": ");
  if (colon != std::string::npos && std::regex_match(rest.substr(0, colon), json_path)) {
    path = py::str(rest.substr(0, colon));
    rest = rest.substr(colon + 2);
  }
  py::object e = g_scene_error(msg, py::arg("file") = f, py::arg("path") = path, py::arg("reason") = rest);
  PyErr_SetObject(g_scene_error.ptr(), e.ptr());
  throw py::error_already_set();
}

std::vector<std::string> override_list(py::handle overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (auto kv : overrides.cast<py::dict>()) {
      std::string key = py::str(kv.first);
      out.push_back(key + "=" + from_py(kv.second, key).dump());
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides)) return {overrides.cast<std::string>()};
  return overrides.cast<std::vector<std::string>>();  // ["camera.fov=30", ...], the CLI's --set
}

py::object load_scene_py(py::object src, py::object overrides, std::optional<std::string> file) {
  std::vector<std::string> sets = override_list(overrides);
  std::unique_ptr<Scene> s;
  std::string name;
  try {
    if (py::isinstance<py::dict>(src)) {
      name = file.value_or("");
      json j = from_py(src, "scene");
      py::gil_scoped_release release;
      s = load_scene_json(std::move(j), name, sets);
    } else {
      // fsdecode: a str, a bytes path or an os.PathLike (str(b"x") would be the text "b'x'").
      name = py::str(py::module_::import("os").attr("fsdecode")(src));
      if (name.find('\0') != std::string::npos) throw py::value_error("path: holds a NUL byte");
      py::gil_scoped_release release;
      s = load_scene(name, sets);
    }
  } catch (const InputError& e) {
    raise_scene_error(e.what(), name);
  }
  auto p = std::make_unique<PyScene>();
  p->scene = std::move(s);
  return py::cast(std::move(p));
}

// --- Render -----------------------------------------------------------------------------------------
// The render runs on a worker thread while the calling thread, every 50 ms, takes the GIL to run
// Python's signal handlers (a KeyboardInterrupt cancels the render through RenderOptions::cancel)
// and to call `progress` with the latest fraction.
py::object render_py(py::object scene_obj, std::optional<long long> spp, std::optional<long long> seed, long long threads,
                     py::object progress) {
  const Scene& scene = *scene_obj.cast<PyScene&>().scene;
  RenderOptions ro;
  if (spp) ro.spp = count_in("spp", *spp, 1, 1 << 30);
  if (seed) {
    if (*seed < 0 || *seed > kMaxSeed) throw py::value_error("seed: " + std::to_string(*seed) + " not in [0, 2^53]");
    ro.seed = uint64_t(*seed);
  }
  ro.threads = count_in("threads", threads, 0, kMaxThreads);
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) throw py::value_error("progress: expected a callable taking a fraction");
  std::atomic<bool> cancel{false};
  std::atomic<double> fraction{-1};
  ro.cancel = &cancel;
  if (!progress.is_none()) ro.progress = [&fraction](double f) { fraction.store(f); };

  bool python_error = false;
  std::optional<RenderResult> result;
  {
    py::gil_scoped_release release;
    auto fut = std::async(std::launch::async, [&] { return render_image(scene, ro); });
    double reported = -1;
    while (fut.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        python_error = true;
        break;
      }
      double f = fraction.load();
      if (!progress.is_none() && f != reported && f >= 0) {
        reported = f;
        try {
          progress(f);
        } catch (py::error_already_set& e) {
          e.restore();
          python_error = true;
          break;
        }
      }
    }
    if (python_error) {
      cancel = true;
      fut.wait();
      try {
        fut.get();
      } catch (...) {
      }
    } else {
      result = fut.get();  // InputError etc. propagate
    }
  }
  if (python_error) throw py::error_already_set();
  if (!progress.is_none()) progress(1.0);
  auto p = std::make_unique<PyImage>();
  p->img = std::move(result->image);
  p->half = scene.film.half;
  p->has_beauty = scene.integrator->has_beauty();
  return py::cast(std::move(p));
}

// The CLI's warning for a half EXR whose brightest values will be stored as ±65504, as a
// RuntimeWarning (the file says how many in sweep:halfClampedValues). Given before the write, so
// warnings turned into errors raise with nothing written.
void warn_half_overflow(const std::string& path, const Image& img) {
  if (std::string msg = half_overflow_warning(path, img); !msg.empty()) {
    msg += " (half=False keeps them)";
    if (PyErr_WarnEx(PyExc_RuntimeWarning, msg.c_str(), 1) != 0) throw py::error_already_set();
  }
}

void write_py(PyImage& p, const std::string& path, py::object preview, py::object exposure, std::optional<bool> half) {
  // The CLI's rule for output names (any case of .exr; an existing device or FIFO is refused).
  require_output_file(path, "path", {".exr"});
  WriteOptions wo;
  wo.pixel_type = half.value_or(p.half) ? PixelType::Half : PixelType::Float;
  if (py::isinstance<py::str>(exposure) && exposure.cast<std::string>() == "auto") wo.auto_exposure = true;
  else {
    double ev = finite("exposure", exposure.cast<double>());
    if (std::abs(ev) > 64) throw py::value_error("exposure: expected a finite number of stops in [-64, 64], or \"auto\"");
    wo.preview_exposure = float(ev);
  }
  bool rgb = p.img.channel_index("R") >= 0 && p.img.channel_index("G") >= 0 && p.img.channel_index("B") >= 0;
  if (py::isinstance<py::str>(preview)) {
    std::string pv = preview.cast<std::string>();
    require_output_file(pv, "preview", {".png", ".jpg", ".jpeg"});
    wo.preview = pv;
  } else if (preview.cast<bool>() && p.has_beauty && rgb) {
    wo.preview = std::filesystem::path(path).replace_extension(".png").string();
  }
  if (wo.pixel_type == PixelType::Half) warn_half_overflow(path, p.img);
  py::gil_scoped_release release;
  write_render(path, p.img, wo);
}

// The FFT thread count is process-wide (post/fft.h): a call sets it and computes under this lock, so
// calls from several Python threads each run as the CLI's would.
std::mutex g_fft_mutex;
struct FftThreads {  // sets the count for one call, and back to the default (all cores) after it
  explicit FftThreads(int n) { post::set_fft_threads(n); }
  ~FftThreads() { post::set_fft_threads(0); }
};

// --- Post ---------------------------------------------------------------------------------------------
py::object deconvolve_py(py::object image, py::object psf, const std::string& method, const std::string& prior,
                         std::optional<double> nsr, std::optional<double> noise_sigma, std::optional<double> gamma,
                         const std::string& boundary, long long iterations, long long threads) {
  post::DeconvolveOptions d;
  if (method == "wiener") d.method = post::DeconvMethod::Wiener;
  else if (method == "rl") d.method = post::DeconvMethod::RichardsonLucy;
  else throw py::value_error("method: unknown method \"" + method + "\" (wiener or rl)");
  if (prior == "constant") d.wiener.prior = post::PriorKind::Constant;
  else if (prior == "powerlaw") d.wiener.prior = post::PriorKind::PowerLaw;
  else throw py::value_error("prior: unknown prior \"" + prior + "\" (constant or powerlaw)");
  d.boundary = post::parse_boundary(boundary, "boundary");
  if (nsr) d.wiener.nsr = finite_nonnegative("nsr", *nsr);
  if (noise_sigma) d.wiener.noise_sigma = finite_nonnegative("noise_sigma", *noise_sigma);
  if (gamma) d.wiener.gamma = finite_positive("gamma", *gamma);
  if (d.method == post::DeconvMethod::Wiener) {
    if (d.wiener.prior == post::PriorKind::Constant && !d.wiener.nsr && !d.wiener.noise_sigma)
      throw py::value_error("prior \"constant\" needs nsr=K or noise_sigma=S");
    if (d.wiener.prior == post::PriorKind::PowerLaw && !d.wiener.noise_sigma)
      throw py::value_error("prior \"powerlaw\" needs noise_sigma=S");
  }
  // The CLI's cap: each iteration is 4 FFTs, and the call cannot be interrupted.
  d.rl_iterations = count_in("iterations", iterations, 1, 10000);
  int nthreads = count_in("threads", threads, 0, kMaxThreads);
  Image in = finite_image(image, "image");
  post::Plane p = psf_plane(psf);
  Image out;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(g_fft_mutex);
    FftThreads fft_threads(nthreads);
    out = post::deconvolve_image(in, p, d);
  }
  require_finite_result(out, "result");
  return like_input(image, std::move(out));
}

py::object convolve_py(py::object image, py::object psf, const std::string& boundary, long long threads) {
  post::Boundary b = post::parse_boundary(boundary, "boundary");
  if (b == post::Boundary::Taper) throw py::value_error("boundary: taper is a deconvolution boundary; use periodic or pad");
  int nthreads = count_in("threads", threads, 0, kMaxThreads);
  Image img = finite_image(image, "image");
  post::Plane p = psf_plane(psf);
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(g_fft_mutex);
    FftThreads fft_threads(nthreads);
    for (int c = 0; c < img.nchannels(); ++c)
      img.set_plane(c, post::convolve_plane(post::Plane(img.width, img.height, img.plane(c)), p, b).px);
  }
  img.metadata["sweep:convolve.boundary"] = post::boundary_name(b);
  require_finite_result(img, "result");
  return like_input(image, std::move(img));
}

py::object noise_py(py::object image, double gaussian, std::optional<double> poisson, long long seed) {
  post::NoiseParams p;
  p.gaussian_sigma = finite_nonnegative("gaussian", gaussian);
  if (poisson) p.poisson_photons = finite_positive("poisson", *poisson);
  if (seed < 0 || seed > kMaxSeed) throw py::value_error("seed: " + std::to_string(seed) + " not in [0, 2^53]");
  p.seed = uint64_t(seed);
  Image img = finite_image(image, "image");
  {
    py::gil_scoped_release release;
    post::add_noise(img, p);
  }
  require_finite_result(img, "result");
  return like_input(image, std::move(img));
}

// cmd_metrics.cpp, on arrays: Image objects pair channels by name as the CLI does, arrays by position.
py::object metrics_py(py::object result, py::object reference, bool do_register, long long crop_arg) {
  if (crop_arg < 0) throw py::value_error("crop: expected a pixel count >= 0, got " + std::to_string(crop_arg));
  Image res = finite_image(result, "result"), ref = finite_image(reference, "reference");
  const bool by_name = py::isinstance<PyImage>(result) && py::isinstance<PyImage>(reference);
  if (res.width != ref.width || res.height != ref.height)
    throw py::value_error("result: size " + std::to_string(res.width) + "x" + std::to_string(res.height) +
                          " differs from the reference's " + std::to_string(ref.width) + "x" + std::to_string(ref.height));
  if (crop_arg > std::min(ref.width, ref.height) / 2)
    throw py::value_error("crop: " + std::to_string(crop_arg) + " px leaves nothing of a " + std::to_string(ref.width) + "x" +
                          std::to_string(ref.height) + " image");
  const int crop = int(crop_arg);
  const int w = ref.width - 2 * crop, h = ref.height - 2 * crop;
  if (w < 11 || h < 11) throw py::value_error("crop: " + std::to_string(crop) + " px leaves less than the 11x11 SSIM window");
  if (!by_name && res.nchannels() != ref.nchannels())
    throw py::value_error("result has " + std::to_string(res.nchannels()) + " channels, the reference " + std::to_string(ref.nchannels()));
  std::vector<post::Plane> a, b;
  std::vector<std::string> names;
  for (int c = 0; c < ref.nchannels(); ++c) {
    int rc = !by_name || (res.nchannels() == 1 && ref.nchannels() == 1) ? c : res.channel_index(ref.channels[c]);
    if (rc < 0) throw py::value_error("result: has no channel \"" + ref.channels[c] + "\" (the reference has)");
    a.emplace_back(res.width, res.height, res.plane(rc));
    b.emplace_back(ref.width, ref.height, ref.plane(c));
    names.push_back(ref.channels[c]);
  }
  json out;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(g_fft_mutex);
    if (do_register) {
      post::Shift s = post::estimate_shift(a, b);
      for (auto& p : a) p = post::apply_shift(p, post::Shift{-s.dx, -s.dy});
      out["shift"] = {s.dx, s.dy};
    }
    double mse = 0, ssim_sum = 0;
    for (size_t c = 0; c < a.size(); ++c) {
      post::Plane pa = post::crop_border(a[c], crop), pb = post::crop_border(b[c], crop);
      mse += post::mean_squared_error(pa, pb) / double(a.size());
      ssim_sum += post::ssim(pa, pb);
    }
    double psnr = post::psnr_from_mse(mse);
    out["psnr"] = std::isfinite(psnr) ? json(psnr) : json(nullptr);
    out["ssim"] = ssim_sum / double(a.size());
    out["mse"] = mse;
    out["channels"] = names;
    out["crop"] = crop;
  }
  return to_py(out);
}

// --- PSF and MTF --------------------------------------------------------------------------------------
py::object psf_result(PsfParams& p, py::handle size, long long supersample, long long time_steps, bool as_image_obj) {
  std::tie(p.width, p.height) = size_arg(size);
  p.supersample = count_in("supersample", supersample, INT32_MIN, INT32_MAX);
  p.time_steps = count_in("time_steps", time_steps, INT32_MIN, INT32_MAX);
  validate(p);
  Image img;
  {
    py::gil_scoped_release release;
    img = render_psf(p);
  }
  py::object o = new_image(std::move(img));
  if (as_image_obj) return o;
  return view2d(o);
}

py::object psf_py(const std::string& bokeh, double A, double w, double T, double s, std::pair<double, double> m, py::object size,
                  long long supersample, long long time_steps, bool image) {
  PsfParams p;
  p.bokeh_spec = bokeh;
  p.bokeh = make_bokeh_from_spec(bokeh);
  p.A = finite("A", A);
  p.w = finite("w", w);
  p.T = finite("T", T);
  p.s = finite("s", s);
  p.m = Vec2{float(finite("m", m.first)), float(finite("m", m.second))};
  return psf_result(p, size, supersample, time_steps, image);
}

py::object mtf_py(const std::string& bokeh, double A, double w, double T, double S, std::optional<double> M, double f,
                  double angle, double rho, long long n_s, long long n_m, bool dft) {
  MtfSetup s;
  s.bokeh = make_bokeh_from_spec(bokeh);
  s.A = finite("A", A);
  s.w = finite("w", w);
  s.T = finite("T", T);
  s.S = finite("S", S);
  s.f = finite("f", f);
  s.angle = finite("angle", angle) * kPiD / 180;
  s.rho = finite("rho", rho);
  s.n_s = count_in("n_s", n_s, INT32_MIN, INT32_MAX);
  s.n_m = count_in("n_m", n_m, INT32_MIN, INT32_MAX);
  s.M = M ? finite("M", *M) : 0;
  if (M && !(s.M > 0)) throw py::value_error("M: must be > 0");
  validate(s);
  json j;
  {
    py::gil_scoped_release release;
    j = mtf_analysis(s, bokeh, dft, nullptr);
  }
  return to_py(j);
}

py::object table1_py(double A, double w, double T, double S, double f) {
  finite("A", A), finite("w", w), finite("T", T), finite("S", S), finite("f", f);
  if (!(A > 0 && T > 0 && S > 0 && f > 0 && w != 0)) throw py::value_error("table1: A, T, S, f must be > 0 and w != 0");
  json t;
  {
    py::gil_scoped_release release;
    t = table1(A, w, T, S, f, {0.5, 0.75, 1.0});
  }
  return to_py(t);
}

}  // namespace
}  // namespace sweep::python

using namespace sweep;
using namespace sweep::python;

PYBIND11_MODULE(sweep, m) {
  m.doc() = "Sweep, the spectral path tracer with a focus-sweep camera (python/README.md)";
  m.attr("__version__") = SWEEP_VERSION;

  py::dict ns;
  ns["__builtins__"] = py::module_::import("builtins");
  py::exec(R"(
class SceneError(ValueError):
    """A scene that does not load: the one-line message "file: json.path: reason", split into
    .file (or None), .path (the JSON path, or None) and .reason."""
    def __init__(self, message, file=None, path=None, reason=None):
        super().__init__(message)
        self.message, self.file, self.path, self.reason = message, file, path, reason if reason is not None else message
)", ns);
  g_scene_error = py::object(ns["SceneError"]).release();
  g_scene_error.attr("__module__") = "sweep";
  m.attr("SceneError") = g_scene_error;

  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const InputError& x) {
      PyErr_SetString(PyExc_ValueError, printable_line(x.what()).c_str());
    } catch (const std::invalid_argument& x) {
      PyErr_SetString(PyExc_ValueError, printable_line(x.what()).c_str());
    } catch (const py::cast_error& x) {
      // A value of the wrong type met inside a function (psf(size=17.5), an overrides list of
      // numbers): bad input like any other, not a RuntimeError.
      PyErr_SetString(PyExc_ValueError, printable_line(x.what()).c_str());
    } catch (const json::exception& x) {
      // What the JSON library refuses in a dict scene (a lone surrogate is not UTF-8).
      PyErr_SetString(PyExc_ValueError, printable_line(x.what()).c_str());
    }
  });

  py::class_<PyScene>(m, "Scene", "A loaded scene (sweep.load_scene)")
      .def("info", [](const PyScene& s) { return to_py(describe_scene(*s.scene)); },
           "What the scene resolves to: the JSON `sweep info` prints, as a dict")
      .def("warnings", [](const PyScene& s) { return sweep_range_warnings(*s.scene); },
           "The lines `sweep info` warns with: objects outside the focus sweep's ranges")
      .def_property_readonly("file", [](const PyScene& s) { return s.scene->file; })
      .def_property_readonly("resolution", [](const PyScene& s) { return std::make_pair(s.scene->film.width, s.scene->film.height); })
      .def_property_readonly("spp", [](const PyScene& s) { return s.scene->spp; })
      .def_property_readonly("seed", [](const PyScene& s) { return s.scene->seed; })
      .def("__repr__", [](const PyScene& s) {
        return "<sweep.Scene " + (s.scene->file.empty() ? std::string("(dict)") : s.scene->file) + " " +
               std::to_string(s.scene->film.width) + "x" + std::to_string(s.scene->film.height) + ">";
      });

  py::class_<PyImage>(m, "Image",
                      "Float pixels with named channels and EXR header metadata. np.asarray(img) and img.array are an "
                      "H x W x C float32 view of its pixels (no copy; the array's base is the Image).")
      .def(py::init([](py::object array, std::optional<std::vector<std::string>> channels, py::object metadata) {
             auto p = std::make_unique<PyImage>();
             p->img = image_from_array(array, channels);
             if (!metadata.is_none()) p->img.metadata = from_py(metadata, "metadata");
             if (!p->img.metadata.is_object()) throw py::value_error("metadata: expected a dict");
             return p;
           }),
           py::arg("array"), py::arg("channels") = py::none(), py::arg("metadata") = py::none())
      .def_property_readonly("array", [](py::object self) { return view(self); })
      .def("__array__", [](py::object self, py::object dtype) {
             py::array a = view(self);
             return dtype.is_none() ? py::object(a) : a.attr("astype")(dtype);
           }, py::arg("dtype") = py::none())
      .def_property_readonly("shape", [](const PyImage& p) { return py::make_tuple(p.img.height, p.img.width, p.img.nchannels()); })
      .def_property_readonly("width", [](const PyImage& p) { return p.img.width; })
      .def_property_readonly("height", [](const PyImage& p) { return p.img.height; })
      .def_property_readonly("channels", [](const PyImage& p) { return p.img.channels; })
      .def_property("metadata", [](const PyImage& p) { return to_py(metadata_values(p.img.metadata)); },
                    [](PyImage& p, py::object md) {
                      json j = from_py(md, "metadata");
                      require_metadata_dict(j);
                      p.img.metadata = j;
                    }, "The header attributes as a dict (a copy: assign a whole dict to change them)")
      .def("__getitem__", [](py::object self, py::object key) -> py::object {
             PyImage& p = self.cast<PyImage&>();
             if (py::isinstance<py::str>(key)) {
               int c = p.img.channel_index(key.cast<std::string>());
               if (c < 0) throw py::key_error("no channel \"" + key.cast<std::string>() + "\"");
               return view(self)[py::make_tuple(py::ellipsis(), c)];
             }
             return view(self)[key];
           }, "img[\"Z\"]: one channel as an H x W view; any other key indexes the H x W x C array")
      .def("__setitem__", [](py::object self, py::object key, py::object value) {
             view(self).attr("__setitem__")(key, value);
           })
      .def("__len__", [](const PyImage& p) { return p.img.height; })
      .def("write", &write_py, py::arg("path"), py::arg("preview") = true, py::arg("exposure") = py::float_(0.0),
           py::arg("half") = py::none(),
           "EXR (and, for an RGB render, the PNG preview PATH.png, or preview=\"file.png\"; preview=False: none) written "
           "atomically as one transaction, as `sweep render` writes them; exposure: stops or \"auto\"")
      .def("__repr__", [](const PyImage& p) {
        std::string ch;
        for (auto& c : p.img.channels) ch += (ch.empty() ? "" : ",") + c;
        return "<sweep.Image " + std::to_string(p.img.width) + "x" + std::to_string(p.img.height) + " [" + ch + "]>";
      });

  m.def("load_scene", &load_scene_py, py::arg("scene"), py::arg("overrides") = py::none(), py::arg("file") = py::none(),
        "A scene from a file path or a dict, with overrides {\"camera.fov\": 30} (or the CLI's [\"camera.fov=30\"]) applied "
        "first; file names a dict scene in messages and resolves its relative paths. Raises SceneError.");
  m.def("render", &render_py, py::arg("scene"), py::arg("spp") = py::none(), py::arg("seed") = py::none(),
        py::arg("threads") = 0, py::arg("progress") = py::none(),
        "Renders (spp and seed default to the scene's) to an Image with every channel and header attribute of "
        "`sweep render`. Releases the GIL; Ctrl-C cancels it (KeyboardInterrupt); progress(fraction) is called from "
        "the calling thread.");
  m.def("psf", &psf_py, py::arg("bokeh") = "disc", py::arg("A") = 100.0, py::arg("w") = 1.0, py::arg("T") = 1.0,
        py::arg("s") = 0.0, py::arg("m") = std::make_pair(0.0, 0.0), py::arg("size") = 257, py::arg("supersample") = 4,
        py::arg("time_steps") = 0, py::arg("image") = false,
        "The analytic focus-sweep PSF (`sweep psf`, same defaults) as a unit-sum H x W float32 array (image=True: "
        "an Image with its sweep:psf.* header)");
  m.def("psf_from_scene", [](py::object scene, std::optional<std::string> object, py::object size, long long supersample,
                             long long time_steps, bool image) {
          PsfParams p = psf_params_from_scene(*scene.cast<PyScene&>().scene, object);
          return psf_result(p, size, supersample, time_steps, image);
        }, py::arg("scene"), py::arg("object") = py::none(), py::arg("size") = 257, py::arg("supersample") = 4,
        py::arg("time_steps") = 0, py::arg("image") = false,
        "`sweep psf --from-scene`: the PSF of the scene's camera for an object, or (None) the centre PSF");
  m.def("mtf", &mtf_py, py::arg("bokeh") = "bowl", py::arg("A") = 100.0, py::arg("w") = 1.0, py::arg("T") = 1.0,
        py::arg("S") = 1.0, py::arg("M") = py::none(), py::arg("f") = 0.1, py::arg("angle") = 0.0, py::arg("rho") = 1.0,
        py::arg("n_s") = 21, py::arg("n_m") = 41, py::arg("dft") = false,
        "`sweep mtf --json` as a dict (angle in degrees, as --f-angle)");
  m.def("table1", &table1_py, py::arg("A") = 100.0, py::arg("w") = 1.0, py::arg("T") = 1.0, py::arg("S") = 1.0,
        py::arg("f") = 0.1, "`sweep mtf --table1 --json` as a dict");
  m.def("deconvolve", &deconvolve_py, py::arg("image"), py::arg("psf"), py::arg("method") = "wiener",
        py::arg("prior") = "powerlaw", py::arg("nsr") = py::none(), py::arg("noise_sigma") = py::none(),
        py::arg("gamma") = py::none(), py::arg("boundary") = "taper", py::arg("iterations") = 30, py::arg("threads") = 0,
        "`sweep deconvolve` (same defaults): an Image for an Image, an array for an array");
  m.def("convolve", &convolve_py, py::arg("image"), py::arg("psf"), py::arg("boundary") = "periodic", py::arg("threads") = 0,
        "`sweep convolve`: every channel blurred by the PSF");
  m.def("add_noise", &noise_py, py::arg("image"), py::arg("gaussian"), py::arg("poisson") = py::none(), py::kw_only(),
        py::arg("seed"), "`sweep noise`: a noisy copy, deterministic for the seed");
  m.def("metrics", &metrics_py, py::arg("result"), py::arg("reference"), py::arg("register") = false, py::arg("crop") = 0,
        "`sweep metrics`: {psnr, ssim, mse, channels, crop[, shift]}");
  m.def("read_exr", [](const std::string& path) {
          if (!std::filesystem::exists(path)) {
            PyErr_SetObject(PyExc_FileNotFoundError, py::make_tuple(2, "No such file", path).ptr());
            throw py::error_already_set();
          }
          Image img;
          {
            py::gil_scoped_release release;
            img = read_image(path);
          }
          return new_image(std::move(img));
        }, py::arg("path"), "An image file (EXR or any format OpenImageIO reads) as an Image");
  m.def("write_exr", [](const std::string& path, py::object array, std::optional<std::vector<std::string>> channels,
                        py::object metadata, bool half) {
          require_output_file(path, "path", {".exr"});
          Image img;
          if (py::isinstance<PyImage>(array) && !channels) img = array.cast<PyImage&>().img;
          else img = image_from_array(array, channels);
          if (!metadata.is_none()) {
            json j = from_py(metadata, "metadata");
            require_metadata_dict(j);
            img.metadata = j;
          }
          if (half) warn_half_overflow(path, img);
          py::gil_scoped_release release;
          write_exr(path, img, half ? PixelType::Half : PixelType::Float);
        }, py::arg("path"), py::arg("array"), py::arg("channels") = py::none(), py::arg("metadata") = py::none(),
        py::arg("half") = false,
        "An EXR (atomic) of an H x W [x C] array (channels default Y / R,G,B / R,G,B,A) or an Image");

  // The pure-Python dataset reader (python/sweep_data), imported on first use.
  py::exec(R"(
_DATASET_NAMES = ("open_dataset", "Dataset", "read_spectral", "spectral_wavelength_nm", "ITEM_FILES")
def __getattr__(name):
    if name == "dataset" or name in _DATASET_NAMES:
        import sweep_data
        return sweep_data if name == "dataset" else getattr(sweep_data, name)
    raise AttributeError("module 'sweep' has no attribute " + repr(name))
)", m.attr("__dict__"));
}
