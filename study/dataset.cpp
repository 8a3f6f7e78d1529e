#include "study/dataset.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "camera/psf_from_scene.h"
#include "post/noise.h"
#include "renderer/api.h"
#include "renderer/error.h"
#include "renderer/image_io.h"
#include "renderer/input_file.h"
#include "study/compare_scenes.h"

namespace sweep::study {
namespace {

namespace fs = std::filesystem;

std::string item_name(int64_t id) {
  char b[32];
  std::snprintf(b, sizeof b, "%06lld", (long long)id);
  return b;
}

std::string host_name() {
  char h[256] = {0};
  if (gethostname(h, sizeof h - 1) != 0) return "unknown";
  return h;
}

double cpu_now() { return double(std::clock()) / CLOCKS_PER_SEC; }

// xxh64 (seed 0) of a file's bytes as 16 hex digits, and its size.
std::pair<std::string, uint64_t> hash_file(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot read: " + std::strerror(errno));
  XXH64_state_t* st = XXH64_createState();
  XXH64_reset(st, 0);
  std::vector<char> buf(1 << 20);
  uint64_t bytes = 0;
  for (;;) {
    ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      XXH64_freeState(st);
      throw InputError(path + ": read error: " + std::strerror(errno));
    }
    if (n == 0) break;
    XXH64_update(st, buf.data(), size_t(n));
    bytes += uint64_t(n);
  }
  ::close(fd);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)XXH64_digest(st));
  XXH64_freeState(st);
  return {hex, bytes};
}


// A folder of the dataset, made if missing: a file or a symlink loop in its place is the input's
// fault (one line, exit 2), not an internal error.
void make_folder(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec || !fs::is_directory(path, ec)) throw InputError(path + ": cannot create the folder: " + (ec ? ec.message() : "a file is in its place"));
}

json read_json_file(const std::string& path) { return parse_json_input(read_text_input(path, "dataset file"), path); }

struct Dataset {
  std::string dir;
  json info;
  DatasetSpec spec;
  std::vector<PlannedItem> plan;
  int shards = 1;
};

Dataset open_dataset_dir(const std::string& ds) {
  Dataset d;
  d.dir = ds;
  const std::string info_path = ds + "/dataset.json";
  struct stat st{};
  if (::stat(info_path.c_str(), &st) != 0) throw InputError(ds + ": not a dataset (no dataset.json; run sweep dataset plan first)");
  d.info = read_json_file(info_path);
  if (d.info.value("schema", "") != kDatasetSchema)
    throw InputError(info_path + ": schema: expected \"" + std::string(kDatasetSchema) + "\"");
  const json& sh = d.info.contains("shards") ? d.info["shards"] : json();
  if (!sh.is_number_integer() || sh.get<int64_t>() < 1 || sh.get<int64_t>() > 1000000)
    throw InputError(info_path + ": shards: expected a whole number from 1 to 1000000");
  d.shards = sh.get<int>();
  if (!d.info.contains("spec_file") || !d.info["spec_file"].is_string() || !d.info.contains("spec"))
    throw InputError(info_path + ": spec_file, spec: missing (not a dataset.json that sweep dataset plan wrote)");
  d.spec = dataset_spec_from_json(d.info["spec"], d.info["spec_file"].get<std::string>());
  // The plan is streamed (10^7 items make ~5 GB), so it is checked to be a regular file first: a
  // folder read as empty, and a link to /dev/zero read gigabytes.
  const std::string plan_path = ds + "/plan.jsonl";
  if (std::string problem = input_file_problem(plan_path); !problem.empty()) throw InputError(plan_path + ": " + problem);
  std::ifstream plan(plan_path);
  if (!plan) throw InputError(plan_path + ": cannot read");
  std::string line;
  int64_t n = 0;
  // Ids run from 0 to items - 1 (dataset.json's count): one bit each (a set of 10^7 ids took 0.5 GB).
  const json& items_value = d.info.contains("items") ? d.info["items"] : json();
  if (!items_value.is_number_unsigned() || items_value.get<uint64_t>() < 1 || items_value.get<uint64_t>() > 10000000)
    throw InputError(info_path + ": items: expected a whole number from 1 to 10^7");
  const uint64_t planned_items = items_value.get<uint64_t>();
  std::vector<bool> seen(planned_items, false);
  while (std::getline(plan, line)) {
    ++n;
    if (line.empty()) continue;
    // Every field is checked: an edited plan must fail here in one line, not index a shard that
    // does not exist (a crash) or fail later as an internal error.
    const std::string where = plan_path + ": line " + std::to_string(n) + ": ";
    json j;
    try {
      j = json::parse(line);
    } catch (const std::exception& e) {
      throw InputError(where + "not JSON");
    }
    auto field = [&](const char* key) -> const json& {
      if (!j.is_object() || !j.contains(key)) throw InputError(where + key + ": missing");
      return j[key];
    };
    auto whole = [&](const char* key, uint64_t max) {
      const json& v = field(key);
      if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0))
        throw InputError(where + key + ": expected a whole number, got " + v.dump().substr(0, 40));
      if (v.get<uint64_t>() > max) throw InputError(where + key + ": " + v.dump() + " is out of range (at most " + std::to_string(max) + ")");
      return v.get<uint64_t>();
    };
    PlannedItem it;
    it.id = int64_t(whole("id", planned_items - 1));
    if (seen[size_t(it.id)]) throw InputError(where + "id: item " + std::to_string(it.id) + " is planned twice");
    seen[size_t(it.id)] = true;
    it.seed = whole("seed", uint64_t(1) << 53);
    it.shard = int(whole("shard", uint64_t(d.shards - 1)));
    const json& ov = field("overrides");
    if (!ov.is_array()) throw InputError(where + "overrides: expected an array of strings");
    for (const json& o : ov) {
      if (!o.is_string()) throw InputError(where + "overrides: expected an array of strings");
      it.overrides.push_back(o.get<std::string>());
    }
    const json& noise = field("noise");
    const bool sigma_ok = noise.is_object() && noise.contains("gaussian_sigma") && noise["gaussian_sigma"].is_number() &&
                          noise["gaussian_sigma"].get<double>() >= 0;
    const bool photons_ok = noise.is_object() && noise.contains("poisson_photons") &&
                            (noise["poisson_photons"].is_null() ||
                             (noise["poisson_photons"].is_number() && noise["poisson_photons"].get<double>() > 0));
    const bool seed_ok = noise.is_object() && noise.contains("seed") && noise["seed"].is_number_unsigned();
    if (!sigma_ok || !photons_ok || !seed_ok)
      throw InputError(where + "noise: expected {\"gaussian_sigma\": >= 0, \"poisson_photons\": null or > 0, \"seed\": a whole number}");
    it.noise = noise;
    d.plan.push_back(std::move(it));
  }
  return d;
}

std::string manifest_path(const Dataset& d, int shard) { return d.dir + "/manifest/shard-" + std::to_string(shard) + ".jsonl"; }

// A manifest record as dataset render appends it: {"id": whole number, "files": {name: {"bytes":
// whole number, "xxh64": 16 hex digits}}} naming exactly the item's four files (a record that
// names fewer would let an item with missing files count as done).
bool well_formed_record(const json& j) {
  if (!j.is_object() || !j.contains("id") || !j["id"].is_number_unsigned() || !j.contains("files") || !j["files"].is_object() ||
      j["files"].size() != 4)
    return false;
  static const std::set<std::string> kNames = {"blurred.exr", "sharp.exr", "psf.exr", "labels.json"};
  for (auto& [name, f] : j["files"].items()) {
    if (!kNames.count(name) || !f.is_object() || !f.contains("bytes") || !f["bytes"].is_number_unsigned() || !f.contains("xxh64") ||
        !f["xxh64"].is_string() || f["xxh64"].get<std::string>().size() != 16 ||
        f["xxh64"].get<std::string>().find_first_not_of("0123456789abcdef") != std::string::npos)
      return false;
  }
  return true;
}

struct Manifest {
  std::map<int64_t, json> records;  // id -> record
  std::vector<int64_t> malformed;   // lines that are JSON but not a record (edited by hand)
};

// One shard's manifest. A line that is not JSON (a torn append, from a crash mid-write) is ignored;
// a JSON line that is not a well-formed record is not trusted either (it names no files to stat or
// hash), and verify reports it. Either way its item counts as not done: render adopts its folder
// if it is complete, or renders it again.
Manifest read_manifest(const std::string& path) {
  Manifest out;
  if (!input_file_problem(path).empty()) return out;  // none yet (or not a file: nothing is done)
  std::ifstream f(path);
  std::string line;
  int64_t n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    json j;
    try {
      j = json::parse(line);
    } catch (const std::exception&) {
      continue;
    }
    if (!well_formed_record(j)) {
      out.malformed.push_back(n);
      continue;
    }
    out.records[int64_t(j["id"].get<uint64_t>())] = j;
  }
  return out;
}

json files_entry(const std::string& folder) {
  json files = json::object();
  for (const char* f : {"blurred.exr", "sharp.exr", "psf.exr", "labels.json"}) {
    auto [hex, bytes] = hash_file(folder + "/" + f);
    files[f] = {{"bytes", bytes}, {"xxh64", hex}};
  }
  return files;
}

// R, G, B and spectral channels only (the film may carry AOVs the dataset keeps in sharp.exr).
Image beauty_channels(const Image& in) {
  std::vector<int> keep;
  std::vector<std::string> names;
  for (int c = 0; c < in.nchannels(); ++c) {
    const std::string& n = in.channels[c];
    if (n == "R" || n == "G" || n == "B" || n.rfind("S0.", 0) == 0) keep.push_back(c), names.push_back(n);
  }
  Image out(in.width, in.height, names);
  out.metadata = in.metadata;
  out.metadata.erase("sweep:renderSeconds");  // the one attribute that differs between runs
  for (size_t k = 0; k < keep.size(); ++k) out.set_plane(int(k), in.plane(keep[k]));
  return out;
}

json affine_json(const Affine& a) { return json(std::vector<float>(a.m.begin(), a.m.end())); }

// Renders one item's four files into `folder` (which exists and is empty).
double render_item_files(const DatasetSpec& spec, const PlannedItem& item, const std::string& folder, int threads) {
  std::vector<std::string> ov = spec.set;
  ov.insert(ov.end(), item.overrides.begin(), item.overrides.end());
  if (spec.spectral_buckets) {
    ov.push_back("film.type=spectral");
    ov.push_back("film.buckets=" + std::to_string(*spec.spectral_buckets));
  }
  auto scene = load_scene(spec.scene, ov);
  double render_cpu = 0;
  RenderOptions ro;
  ro.threads = threads;
  RenderResult r = render_image(*scene, ro);
  render_cpu += r.cpu_seconds;
  Image blurred = beauty_channels(r.image);
  post::NoiseParams np;
  np.gaussian_sigma = item.noise["gaussian_sigma"].get<double>();
  if (!item.noise["poisson_photons"].is_null()) np.poisson_photons = item.noise["poisson_photons"].get<double>();
  np.seed = item.noise["seed"].get<uint64_t>();
  post::add_noise(blurred, np);
  // A noise level the spec allows can still overflow (a sigma of 1e300 gives inf everywhere).
  require_finite_result(blurred, folder + "/blurred.exr");
  blurred.metadata["sweep:dataset.item"] = double(item.id);
  write_exr(folder + "/blurred.exr", blurred);

  // The sharp ground truth: a pinhole, objects at t = 0; R, G, B at up to 64 spp (a pinhole's
  // pixel integral converges fast), Z and objectId of the ray through each pixel centre.
  json gt = ground_truth_json(*scene);
  gt["integrator"].erase("aovs");
  gt["film"]["type"] = "rgb";
  gt["film"].erase("buckets");
  gt["sampler"]["spp"] = std::min(scene->spp, 64);
  auto gt_scene = load_scene_json(gt, scene->file, {});
  RenderResult g = render_image(*gt_scene, ro);
  render_cpu += g.cpu_seconds;
  json aov = ground_truth_json(*scene);
  aov["integrator"] = {{"type", "aov"}, {"channels", {"Z", "objectId"}}};
  aov["film"] = {{"resolution", {scene->film.width, scene->film.height}}, {"filter", {{"type", "box"}, {"radius", 1e-4}}}};
  aov["sampler"]["spp"] = 1;
  auto aov_scene = load_scene_json(aov, scene->file, {});
  RenderResult a = render_image(*aov_scene, ro);
  Image sharp(g.image.width, g.image.height, {"R", "G", "B", "Z", "objectId"});
  sharp.metadata = g.image.metadata;
  sharp.metadata.erase("sweep:renderSeconds");
  for (int c = 0; c < 3; ++c) sharp.set_plane(c, g.image.plane(g.image.channel_index(sharp.channels[c])));
  sharp.set_plane(3, a.image.plane(a.image.channel_index("Z")));
  sharp.set_plane(4, a.image.plane(a.image.channel_index("objectId")));
  write_exr(folder + "/sharp.exr", sharp);

  // PSFs: the centre PSF and each object's, from the analytic generator.
  std::vector<std::string> names = {"centre"};
  std::vector<std::vector<float>> planes;
  PsfParams pc = psf_params_from_scene(*scene, std::nullopt);
  planes.push_back(render_psf(pc).plane(0));
  for (auto& o : scene->objects) {
    PsfParams po = psf_params_from_scene(*scene, o.name);
    names.push_back(o.name);
    planes.push_back(render_psf(po).plane(0));
  }
  std::vector<std::string> channels;
  for (auto& n : names) channels.push_back(n + ".Y");
  Image psf(pc.width, pc.height, channels);
  for (size_t k = 0; k < planes.size(); ++k) psf.set_plane(int(k), planes[k]);
  psf.metadata["sweep:psf.A"] = pc.A, psf.metadata["sweep:psf.w"] = pc.w, psf.metadata["sweep:psf.T"] = pc.T;
  psf.metadata["sweep:psf.bokeh"] = pc.bokeh->name();
  write_exr(folder + "/psf.exr", psf);

  // Labels.
  auto dict = scene->camera->dictionary();
  json objects = json::array();
  const int idc = 4;
  for (auto& o : scene->objects) {
    ObjectAtCentre c = object_at_exposure_centre(*scene, o);
    json oj = {{"name", o.name}, {"index", o.index}, {"labels", o.labels},
               {"depth", scene->camera->world_to_camera().point(c.position).z}};
    if (auto pd = scene->camera->point_dictionary(c.position, c.velocity); pd && pd->in_front) {
      oj["s"] = pd->s;
      oj["m"] = {pd->m[0], pd->m[1]};
      oj["in_focus_time"] = pd->in_focus_time ? json(*pd->in_focus_time) : json(nullptr);
    }
    int x0 = sharp.width, y0 = sharp.height, x1 = -1, y1 = -1;
    for (int y = 0; y < sharp.height; ++y)
      for (int x = 0; x < sharp.width; ++x)
        if (sharp.at(x, y, idc) == float(o.index)) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    oj["bbox"] = x1 < 0 ? json(nullptr) : json({x0, y0, x1 + 1, y1 + 1});
    // Object to world at shutter open and close (identity for a static object baked into world space).
    oj["transform_open"] = affine_json(o.instanced ? o.motion.at(0.f) : Affine{});
    oj["transform_close"] = affine_json(o.instanced ? o.motion.at(1.f) : Affine{});
    oj["baked"] = !o.instanced;
    objects.push_back(oj);
  }
  json labels = {{"id", item.id}, {"seed", item.seed}, {"spp", scene->spp}, {"noise", item.noise},
                 {"bokeh", scene->resolved["camera"].contains("bokeh") ? scene->resolved["camera"]["bokeh"] : json(nullptr)},
                 {"film", {scene->film.width, scene->film.height}}, {"overrides", item.overrides},
                 {"dictionary", dict ? dictionary_json(*dict) : json(nullptr)}, {"objects", objects},
                 {"sharp_spp", gt["sampler"]["spp"]}};
  write_text_file(folder + "/labels.json", labels.dump(2) + "\n");
  return render_cpu;
}

bool pid_alive(int pid) { return pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM); }

// Removes item temporaries of this host whose process is gone (a crash or kill -9).
void remove_stale_temporaries(const std::string& items_dir) {
  const std::string host = host_name();
  std::error_code ec;
  for (auto& e : fs::directory_iterator(items_dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(".tmp-", 0) != 0) continue;
    // .tmp-<id>-<host>-<pid>-<n>: parsed from the end (a host name may hold '-').
    const size_t a = n.rfind('-');
    if (a == std::string::npos) continue;
    const std::string head = n.substr(0, a);
    const size_t b = head.rfind('-');
    if (b == std::string::npos) continue;
    const std::string rest = head.substr(0, b);
    const int pid = std::atoi(head.c_str() + b + 1);
    if (rest.size() > host.size() + 1 && rest.compare(rest.size() - host.size() - 1, host.size() + 1, "-" + host) == 0 && !pid_alive(pid))
      fs::remove_all(e.path(), ec);
  }
}

class ManifestLock {
 public:
  explicit ManifestLock(const std::string& path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  ~ManifestLock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  void append(const std::string& line, const std::string& path) {
    std::string l = line + "\n";
    if (::write(fd_, l.data(), l.size()) != ssize_t(l.size())) throw InputError(path + ": cannot append: " + std::strerror(errno));
    ::fsync(fd_);
  }

 private:
  int fd_ = -1;
};

void fsync_dir(const std::string& dir) {
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) ::fsync(fd), ::close(fd);
}

}  // namespace

void plan_dataset(const std::string& spec_file, const std::vector<std::string>& overrides, const std::string& ds,
                  const PlanOptions& opts) {
  if (opts.shards < 1 || opts.shards > 1000000) throw InputError("--shards: expected 1 to 1000000, got " + std::to_string(opts.shards));
  DatasetSpec spec = load_dataset_spec(spec_file, overrides);
  int64_t items = spec.items;
  if (opts.items) {
    if (*opts.items < 1) throw InputError("--items: expected a count >= 1");
    items = std::min(items, *opts.items);
  }
  struct stat st{};
  if (::stat((ds + "/dataset.json").c_str(), &st) == 0) {
    json old = read_json_file(ds + "/dataset.json");
    throw InputError(ds + ": already holds a dataset plan (spec " + old.value("spec_hash", "?") + "); plan into a new folder");
  }
  auto base = load_scene(spec.scene, spec.set);
  const std::string spec_text = spec.resolved.dump();
  char spec_hash[17];
  std::snprintf(spec_hash, sizeof spec_hash, "%016llx", (unsigned long long)XXH64(spec_text.data(), spec_text.size(), 0));
  // The plan is built before the folder is made (10^7 items can exhaust memory), and a folder this
  // call made is removed again if writing fails: a failed plan leaves nothing behind.
  std::string plan;
  for (int64_t id = 0; id < items; ++id) plan += plan_item(spec, id, opts.shards).to_json().dump() + "\n";
  // The folder and any missing parents are made one by one, remembering which this call made: if
  // the plan fails, `ds` is removed with its files if this call made it, and the parents it made
  // with rmdir, innermost first, which leaves any another process has put something in since.
  struct RemoveUnlessDone {
    std::vector<std::string> made;  // outermost first; the last is ds
    bool made_ds = false, active = true;
    ~RemoveUnlessDone() {
      if (!active) return;
      std::error_code ignored;
      if (made_ds) fs::remove_all(made.back(), ignored);
      for (size_t k = made.size() - (made_ds ? 1 : 0); k-- > 0;) ::rmdir(made[k].c_str());
    }
  } guard;
  {
    // The path as given, not normalised: "x/../y" is what the kernel resolves (x may be a symlink).
    std::string path = ds;
    while (path.size() > 1 && path.back() == '/') path.pop_back();
    for (size_t i = 1; i <= path.size(); ++i) {
      if (i < path.size() && path[i] != '/') continue;
      const std::string part = path.substr(0, i);
      const std::string last = part.substr(part.find_last_of('/') + 1);
      if (last.empty() || last == "." || last == "..") continue;
      if (::mkdir(part.c_str(), 0777) == 0) {
        guard.made.push_back(part);
      } else if (const int e = errno; e != EEXIST) {
        std::error_code ec;  // some network filesystems say EACCES for a folder that exists
        if (!fs::is_directory(part, ec)) throw InputError(ds + ": cannot create " + part + ": " + std::strerror(e));
      }
    }
    std::error_code ec;
    if (ds.empty()) throw InputError("-o: expected a folder, got an empty name");
    if (!fs::is_directory(ds, ec)) throw InputError(ds + ": cannot create the folder: a file is in its place");
    // Whether the folder the name leads to (whatever "." or ".." it ends in) is one this call made.
    struct stat named{}, last{};
    guard.made_ds = !guard.made.empty() && ::stat(ds.c_str(), &named) == 0 && ::stat(guard.made.back().c_str(), &last) == 0 &&
                    named.st_dev == last.st_dev && named.st_ino == last.st_ino;
  }
  // The plan first, dataset.json last: a folder with dataset.json is a complete plan.
  write_text_file(ds + "/plan.jsonl", plan);
  json info = {{"schema", kDatasetSchema},
               {"sweep_version", SWEEP_VERSION},
               {"spec_file", fs::absolute(spec_file).lexically_normal().string()},
               {"spec", spec.resolved},
               {"spec_overrides", overrides},
               {"spec_hash", spec_hash},
               {"scene_file", fs::absolute(spec.scene).lexically_normal().string()},
               {"scene_hash", base->hash},
               {"root_seed", spec.root_seed},
               {"items", items},
               {"shards", opts.shards},
               {"seed_rule", "item_seed = splitmix64(root_seed ^ splitmix64(id)) >> 11; draw k: (splitmix64(item_seed + k * 0x9E3779B97F4A7C15) >> 11) * 2^-53; render seed item_seed, noise seed item_seed + 1"},
               {"shard_rule", "shard = id % shards"}};
  if (opts.items) info["spec"]["items"] = items;
  write_text_file(ds + "/dataset.json", info.dump(2) + "\n");
  guard.active = false;
}

std::optional<int> shard_from_environment() {
  for (const char* v : {"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"})
    if (const char* s = std::getenv(v); s && *s) {
      char* end = nullptr;
      long k = std::strtol(s, &end, 10);
      if (*end || k < 0 || k > 1000000) throw InputError(std::string(v) + ": expected a shard index, got \"" + s + "\"");
      return int(k);
    }
  return std::nullopt;
}

RenderShardResult render_dataset(const std::string& ds, const RenderShardOptions& opts) {
  Dataset d = open_dataset_dir(ds);
  if (opts.shard && (*opts.shard < 0 || *opts.shard >= d.shards))
    throw InputError("--shard: " + std::to_string(*opts.shard) + " is not a shard of " + ds + " (0 to " + std::to_string(d.shards - 1) + ")");
  if (opts.workers < 1 || opts.workers > 256) throw InputError("--workers: expected 1 to 256");
  {
    auto base = load_scene(d.spec.scene, d.spec.set);
    if (base->hash != d.info.value("scene_hash", ""))
      throw InputError(d.spec.scene + ": the base scene changed since the plan (hash " + base->hash + ", planned " +
                       d.info.value("scene_hash", "") + "); plan a new dataset");
  }
  const std::string items_dir = ds + "/items";
  make_folder(items_dir);
  make_folder(ds + "/manifest");
  remove_stale_temporaries(items_dir);
  const std::string host = host_name();

  std::vector<const PlannedItem*> todo;
  std::map<int, std::set<int64_t>> done;
  for (int k = 0; k < d.shards; ++k)
    if (!opts.shard || *opts.shard == k)
      for (auto& [id, line] : read_manifest(manifest_path(d, k)).records) done[k].insert(id);
  RenderShardResult res;
  for (const PlannedItem& it : d.plan)
    if (!opts.shard || *opts.shard == it.shard) {
      if (done[it.shard].count(it.id)) ++res.already_done;
      else todo.push_back(&it);
    }
  const double cpu0 = cpu_now();
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  const int total_threads = opts.threads > 0 ? opts.threads : hw;
  const int per_worker = std::max(1, total_threads / opts.workers);
  std::atomic<size_t> next{0};
  std::atomic<int> finished{0};
  std::mutex mu;
  std::exception_ptr error;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (;;) {
      size_t k = next++;
      if (k >= todo.size()) return;
      {
        std::lock_guard<std::mutex> g(mu);
        if (error) return;
      }
      const PlannedItem& it = *todo[k];
      const std::string final_dir = items_dir + "/" + item_name(it.id);
      const std::string mpath = manifest_path(d, it.shard);
      std::string tmp;
      try {
        struct stat st{};
        bool adopted = false, rendered = false;
        double seconds = 0, rcpu = 0;
        // Render into a temporary folder, renamed into place only when every file is complete; one
        // that fails (an exception, SIGINT, SIGTERM from scancel) is removed at once, not left for
        // the next run on this host to find (a run elsewhere could not tell its process is gone).
        std::optional<TemporaryFolder> tmp_folder;
        if (::stat(final_dir.c_str(), &st) != 0) {
          tmp = items_dir + "/.tmp-" + item_name(it.id) + "-" + host + "-" + std::to_string(::getpid()) + "-" + std::to_string(k);
          tmp_folder.emplace(tmp);
          const auto s0 = std::chrono::steady_clock::now();
          rcpu = render_item_files(d.spec, it, tmp, per_worker);
          seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
          rendered = true;
        }
        {
          ManifestLock lock(mpath);
          if (read_manifest(mpath).records.count(it.id)) {  // another worker finished it first
            tmp_folder.reset();  // drops our copy
          } else {
            if (!tmp.empty()) {
              if (::rename(tmp.c_str(), final_dir.c_str()) != 0) {
                // The folder appeared meanwhile (another worker): it is complete, ours is the same.
                tmp_folder.reset();
                adopted = true, rendered = false;
              } else {
                tmp_folder->keep();
                fsync_dir(items_dir);
              }
            } else {
              adopted = true;  // a finished folder whose manifest line a crash lost
            }
            json line = {{"id", it.id}, {"seed", it.seed}, {"files", files_entry(final_dir)},
                         {"seconds", seconds}, {"host", host}};
            lock.append(line.dump(), mpath);
          }
        }
        std::lock_guard<std::mutex> g(mu);
        if (rendered) ++res.rendered, res.render_cpu_seconds += rcpu;
        if (adopted) ++res.adopted;
        int n = ++finished;
        if (opts.progress) {
          double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          double rate = n / std::max(el, 1e-9);
          char buf[200];
          std::snprintf(buf, sizeof buf, "%d/%zu items (%d done before), %.2f items/min, ETA %.0f s", n, todo.size(),
                        res.already_done, rate * 60, double(todo.size() - size_t(n)) / rate);
          opts.progress(buf);
        }
      } catch (const InputError& e) {
        // A file that could not be written (a full disk) is named as the item's, not as the
        // temporary folder's, which is gone by now.
        std::string why = e.what();
        if (!tmp.empty())
          for (size_t at; (at = why.find(tmp)) != std::string::npos;) why.replace(at, tmp.size(), final_dir);
        std::lock_guard<std::mutex> g(mu);
        if (!error) error = std::make_exception_ptr(InputError(why));
        return;
      } catch (...) {
        std::lock_guard<std::mutex> g(mu);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < std::min<int>(opts.workers, int(std::max<size_t>(1, todo.size()))); ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  res.cpu_seconds = cpu_now() - cpu0;
  return res;
}

DatasetStatus dataset_status(const std::string& ds) {
  Dataset d = open_dataset_dir(ds);
  DatasetStatus out;
  out.shards.resize(size_t(d.shards));
  std::vector<std::map<int64_t, json>> manifests;
  for (int k = 0; k < d.shards; ++k) {
    out.shards[k].shard = k;
    manifests.push_back(read_manifest(manifest_path(d, k)).records);
  }
  for (const PlannedItem& it : d.plan) {
    ShardStatus& s = out.shards[size_t(it.shard)];
    ++s.planned;
    auto m = manifests[size_t(it.shard)].find(it.id);
    if (m == manifests[size_t(it.shard)].end()) {
      ++s.missing;
      continue;
    }
    bool ok = true;
    for (auto& [name, f] : m->second["files"].items()) {
      struct stat st{};
      const std::string p = ds + "/items/" + item_name(it.id) + "/" + name;
      if (::stat(p.c_str(), &st) != 0 || uint64_t(st.st_size) != f["bytes"].get<uint64_t>()) ok = false;
    }
    ok ? ++s.done : ++s.corrupt;
  }
  for (auto& s : out.shards)
    if (s.missing || s.corrupt) {
      if (!out.resubmit_array.empty()) out.resubmit_array += ',';
      out.resubmit_array += std::to_string(s.shard);
    }
  return out;
}

VerifyResult verify_dataset(const std::string& ds) {
  Dataset d = open_dataset_dir(ds);
  VerifyResult out;
  std::set<int64_t> planned;
  for (auto& it : d.plan) planned.insert(it.id);
  for (int k = 0; k < d.shards; ++k) {
    const Manifest manifest = read_manifest(manifest_path(d, k));
    for (int64_t line : manifest.malformed)
      out.problems.push_back(manifest_path(d, k) + ": line " + std::to_string(line) + ": not a manifest record (its item counts as not done)");
    for (auto& [id, line] : manifest.records) {
      ++out.items;
      if (!planned.count(id)) out.problems.push_back("item " + item_name(id) + ": in shard-" + std::to_string(k) + ".jsonl but not in the plan");
      for (auto& [name, f] : line["files"].items()) {
        ++out.files;
        const std::string p = ds + "/items/" + item_name(id) + "/" + name;
        try {
          auto [hex, bytes] = hash_file(p);
          if (hex != f["xxh64"].get<std::string>() || bytes != f["bytes"].get<uint64_t>())
            out.problems.push_back(p + ": checksum " + hex + " (" + std::to_string(bytes) + " bytes) differs from the manifest's " +
                                   f["xxh64"].get<std::string>() + " (" + std::to_string(f["bytes"].get<uint64_t>()) + " bytes)");
        } catch (const InputError& e) {
          out.problems.push_back(e.what());
        }
      }
    }
  }
  return out;
}

namespace {
// A word for a POSIX shell: single-quoted, with each ' written as '\''.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::string write_slurm_script(const std::string& ds, const std::string& sweep_binary, const SlurmOptions& opts) {
  Dataset d = open_dataset_dir(ds);
  const std::string abs_ds = fs::absolute(ds).lexically_normal().string();
  // #SBATCH lines are not parsed by a shell: a path with a newline or a space would break them.
  for (char c : abs_ds)
    if (c == '\n' || c == '\r' || c == ' ' || c == '%')
      throw InputError(ds + ": the dataset path holds a space, newline or %, which #SBATCH --output cannot take");
  make_folder(ds + "/slurm/logs");
  std::string array = "0-";  // appended: GCC 12's -Wrestrict misfires on "literal" + string (PR 105329)
  array += std::to_string(d.shards - 1);
  if (opts.parallel) {
    if (*opts.parallel < 1) throw InputError("--parallel: expected a count >= 1");
    array += '%';
    array += std::to_string(*opts.parallel);
  }
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Renders one shard of " << abs_ds << " per array task (sweep dataset render takes the shard from\n"
    << "# SLURM_ARRAY_TASK_ID). Safe to requeue or resubmit: finished items are skipped, items are renamed\n"
    << "# into place only when complete. Resubmit what `sweep dataset status` lists with --array=LIST.\n"
    << "#SBATCH --job-name=sweep-dataset\n"
    << "#SBATCH --array=" << array << "\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --output=" << abs_ds << "/slurm/logs/%A_%a.out\n"
    << "#SBATCH --time=" << opts.time << "\n";
  if (!opts.partition.empty()) s << "#SBATCH --partition=" << opts.partition << "\n";
  if (opts.cpus_per_task > 0) s << "#SBATCH --cpus-per-task=" << opts.cpus_per_task << "\n";
  s << "set -euo pipefail\n"
    << "threads=${SLURM_CPUS_PER_TASK:-0}\n"
    << "exec " << shell_quote(sweep_binary) << " dataset render " << shell_quote(abs_ds) << " --threads \"$threads\"\n";
  const std::string path = ds + "/slurm/render.sbatch";
  write_text_file(path, s.str());
  ::chmod(path.c_str(), 0755);
  return path;
}

}  // namespace sweep::study
