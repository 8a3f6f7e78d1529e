#include "renderer/image_io.h"


#include <fcntl.h>
#include <sys/mman.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <memory>
#include <filesystem>

#include <dlfcn.h>

#include <png.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfChromaticitiesAttribute.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFloatVectorAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include "renderer/error.h"
#include "renderer/fd_ostream.h"
#include "renderer/input_file.h"
#include "renderer/install_paths.h"
#include "renderer/params.h"

namespace sweep {
namespace fs = std::filesystem;

int Image::channel_index(const std::string& name) const {
  for (size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return int(i);
  return -1;
}

std::vector<float> Image::plane(int c) const {
  std::vector<float> p(size_t(width) * height);
  for (size_t i = 0; i < p.size(); ++i) p[i] = data[i * channels.size() + c];
  return p;
}

void Image::set_plane(int c, const std::vector<float>& p) {
  for (size_t i = 0; i < p.size(); ++i) data[i * channels.size() + c] = p[i];
}

void require_output_directory(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  fs::path p(path);
  std::error_code ec;
  if (!fs::is_directory(p.has_parent_path() ? p.parent_path() : fs::path("."), ec))
    throw InputError(flag + ": cannot write \"" + path + "\": directory does not exist");
}

std::string lowercase_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

bool is_png_path(const std::string& path) { return lowercase_extension(path) == ".png"; }

bool stores_linear_values(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  return ext == ".exr" || ext == ".hdr" || ext == ".pfm";
}

void require_output_file(const std::string& path, const std::string& flag, std::initializer_list<const char*> extensions) {
  if (path.empty()) return;
  require_output_directory(path, flag);
  // Checked again when the output is renamed into place; here it fails before any work is done.
  // stat, not lstat: a symlink to a device is refused too (out.exr -> /dev/null asks for the data
  // to go nowhere; the rename would instead replace the link with a file).
  if (struct stat st{}; ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw InputError(flag + " " + path + ": exists and is not a regular file");
  const std::string ext = lowercase_extension(path);
  std::string allowed;
  for (const char* e : extensions) {
    if (ext == e) return;
    allowed += std::string(allowed.empty() ? "" : " or ") + e;
  }
  throw InputError(flag + " " + path + ": the file name must end in " + allowed);
}

namespace {

// The open temporaries, in fixed slots a signal handler can read without allocating: files, and
// flat folders (a dataset item being rendered) that go with the files in them.
constexpr int kTempSlots = 64;
char g_temp_path[kTempSlots][4096];
bool g_temp_is_folder[kTempSlots];
std::atomic<bool> g_temp_used[kTempSlots];

int claim_temp_slot(const std::string& p, bool folder = false) {
  if (p.size() >= sizeof g_temp_path[0]) return -1;
  for (int i = 0; i < kTempSlots; ++i) {
    bool expected = false;
    if (g_temp_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_temp_path[i], p.c_str(), p.size() + 1);
      g_temp_is_folder[i] = folder;
      return i;
    }
  }
  return -1;  // more than 64 at once: that one is not cleaned on a signal
}

// Unlinks the files in `path`, then the folder, with async-signal-safe calls only (getdents64
// into a static buffer: opendir allocates).
// A worker thread may add a file between the listing and the rmdir: a few passes.
void remove_flat_folder_in_handler(const char* path) {
  static char buf[8192];
  for (int pass = 0; pass < 3; ++pass) {
    int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    for (long n; (n = ::syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0;) {
      for (long off = 0; off < n;) {
        // struct linux_dirent64: ino (8), off (8), reclen (2), type (1), name.
        unsigned short reclen;
        std::memcpy(&reclen, buf + off + 16, sizeof reclen);
        const char* name = buf + off + 19;
        if (std::strcmp(name, ".") != 0 && std::strcmp(name, "..") != 0) ::unlinkat(fd, name, 0);
        off += reclen;
      }
    }
    ::close(fd);
    if (::rmdir(path) == 0) return;
  }
}

extern "C" void on_terminating_signal(int sig) {
  for (int i = 0; i < kTempSlots; ++i)
    if (g_temp_used[i].load()) {
      if (g_temp_is_folder[i]) remove_flat_folder_in_handler(g_temp_path[i]);
      else ::unlink(g_temp_path[i]);
    }
  const char* msg = sig == SIGINT    ? "sweep: interrupted (SIGINT); unfinished output removed\n"
                    : sig == SIGHUP ? "sweep: hung up (SIGHUP); unfinished output removed\n"
                                    : "sweep: terminated (SIGTERM); unfinished output removed\n";
  ssize_t ignored = ::write(STDERR_FILENO, msg, std::strlen(msg));
  (void)ignored;
  ::_exit(128 + sig);
}

}  // namespace

void remove_temporaries_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_terminating_signal;
  sigemptyset(&sa.sa_mask);
  // SIGHUP: the terminal went away (a dropped ssh session). It and SIGINT keep an "ignore" they
  // inherit: `nohup sweep dataset render ...` must survive the logout, and a shell starts
  // background jobs with SIGINT ignored.
  for (int sig : {SIGINT, SIGHUP}) {
    struct sigaction old {};
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sig, &sa, nullptr);
  }
  sigaction(SIGTERM, &sa, nullptr);
  // Past a file-size limit (ulimit -f) the kernel would kill the process with SIGXFSZ, leaving the
  // temporary; ignored, the write fails with EFBIG instead, which every writer reports and cleans
  // up. (Programs Sweep starts, the plot script and sbatch, inherit it: Python ignores it anyway.)
  signal(SIGXFSZ, SIG_IGN);
}

TemporaryFolder::TemporaryFolder(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  fs::remove_all(path_, ec);
  fs::create_directories(path_);
  slot_ = claim_temp_slot(path_, true);
}

TemporaryFolder::~TemporaryFolder() {
  if (!kept_) {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  if (slot_ >= 0) g_temp_used[slot_] = false;
}

void TemporaryFolder::keep() {
  kept_ = true;
  if (slot_ >= 0) g_temp_used[slot_] = false;
  slot_ = -1;
}

AtomicOutput::AtomicOutput(std::string final_path) : final_(std::move(final_path)) {
  static std::atomic<int> counter{0};
  fs::path f(final_);
  fs::path dir = f.has_parent_path() ? f.parent_path() : fs::path(".");
  // The temporary is created here, exclusively and not through a symlink, under a name with 64
  // random bits: in a folder others can write to, a name derived from the pid alone could be
  // planted beforehand as a symlink, and the writer would then overwrite whatever it points to.
  for (int attempt = 0;; ++attempt) {
    uint64_t r = 0;
    if (::getrandom(&r, sizeof r, 0) != ssize_t(sizeof r)) r = uint64_t(std::chrono::steady_clock::now().time_since_epoch().count()) * 0x9E3779B97F4A7C15ull;
    char tag[17];
    std::snprintf(tag, sizeof tag, "%016llx", (unsigned long long)r);
    // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
    std::string name = ".";
    name += f.stem().string();
    name += ".tmp" + std::to_string(getpid()) + "_" + std::to_string(counter++) + "_" + tag;
    name += f.extension().string();
    temp_ = (dir / name).string();
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd_ >= 0) break;
    if (errno != EEXIST || attempt == 16) throw InputError(final_ + ": cannot write output: " + std::strerror(errno));
  }
  slot_ = claim_temp_slot(temp_);
}

AtomicOutput::~AtomicOutput() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
  if (slot_ >= 0) g_temp_used[slot_] = false;
}

void AtomicOutput::commit() {
  if (committed_ || fd_ < 0) throw std::logic_error(final_ + ": AtomicOutput committed twice");
  // Data the kernel has accepted may still fail to reach the disk (delayed allocation on a full
  // disk, an I/O error): fsync reports it while the old file is still in place.
  int rc = ::fsync(fd_), e = errno;
  if (rc != 0 && e != EINVAL && e != EROFS) throw InputError(final_ + ": cannot write output: " + std::strerror(e));
  // In a folder others can write to, the temporary's name may have been replaced since it was
  // created (by a symlink, or another file): rename only the file this process wrote.
  struct stat ours{}, named{};
  if (::fstat(fd_, &ours) != 0 || ::lstat(temp_.c_str(), &named) != 0 || !S_ISREG(named.st_mode) ||
      named.st_dev != ours.st_dev || named.st_ino != ours.st_ino)
    throw InputError(final_ + ": cannot write output: its temporary " + temp_ + " was replaced by another file");
  ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  // Renaming over a device, a FIFO or a socket would replace it (as root, /dev/full became a
  // 369-byte file), and over a symlink to anything but a regular file it would replace the link:
  // only a regular file, a link to one, or nothing is replaced. A real folder fails in rename.
  if (struct stat st{}; ::lstat(final_.c_str(), &st) == 0) {
    const bool link = S_ISLNK(st.st_mode);
    const bool target_known = !link || ::stat(final_.c_str(), &st) == 0;  // a dangling link is replaced
    if (target_known && !S_ISREG(st.st_mode) && (link || !S_ISDIR(st.st_mode)))
      throw InputError(final_ + ": cannot write output: exists and is not a regular file");
  }
  fs::rename(temp_, final_, ec);
  if (ec) throw InputError(final_ + ": cannot write output: " + ec.message());
  committed_ = true;
  if (slot_ >= 0) g_temp_used[slot_] = false;
}

namespace {

// ---- EXR through OpenEXR directly (fast to load; the common case).

// Attributes OpenEXR itself manages; not metadata of ours.
bool is_structural_attribute(const std::string& n) {
  static const char* names[] = {"channels", "compression", "dataWindow", "displayWindow", "lineOrder",
                                "pixelAspectRatio", "screenWindowCenter", "screenWindowWidth", "tiles", "type",
                                "version", "chunkCount", "name"};
  for (const char* k : names)
    if (n == k) return true;
  return false;
}

// OpenEXR stores channels sorted by name; put R, G, B, A first (as OIIO does), so code and users
// that expect RGB order get it. Lookups by name work either way.
std::vector<std::string> display_order(std::vector<std::string> names) {
  std::vector<std::string> out;
  for (const char* c : {"R", "G", "B", "A"})
    for (auto& n : names)
      if (n == c) out.push_back(n);
  for (auto& n : names)
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

// Refuses (one line, the number needed) an image whose decoded float data would exceed the limit,
// from its header, before anything is allocated: a 100-byte PNG can claim 20000 x 20000.
void check_decoded_size(const std::string& path, long long w, long long h, long long c) {
  if (w < 1 || h < 1 || c < 1) throw InputError(path + ": image header claims an empty image (" + std::to_string(w) + "x" + std::to_string(h) + ")");
  const double gib = double(w) * double(h) * double(c) * 4 / double(1ull << 30), limit = max_image_gib();
  if (gib > limit) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": %lldx%lld with %lld channels needs %.2f GiB decoded, over the %.3g GiB limit (SWEEP_MAX_IMAGE_GIB raises it)",
                  w, h, c, gib, limit);
    throw InputError(path + buf);
  }
  // A header can also claim a size within the limit that its file cannot hold (a few hundred bytes
  // claiming a gigabyte, which a decoder would allocate and fault in before reading past the
  // end). No codec Sweep reads compresses better than deflate's ~1032:1, so a file whose float
  // decode would exceed 8192 times its bytes cannot be a whole image; images below 64 MiB
  // decoded are never refused by this.
  std::error_code ec;
  const double file_bytes = double(fs::file_size(path, ec));
  const double decoded = double(w) * double(h) * double(c) * 4;
  if (!ec && decoded > double(64 << 20) && decoded > 8192.0 * file_bytes) {
    char buf[200];
    std::snprintf(buf, sizeof buf, ": header claims %lldx%lld with %lld channels (%.0f MiB decoded) in a file of %.0f bytes: more than any codec compresses, so the file is truncated or lies",
                  w, h, c, decoded / double(1 << 20), file_bytes);
    throw InputError(path + buf);
  }
}

// The size a PNG's IHDR chunk claims (width, height, channels from the colour type), or false if
// the file does not start like a PNG.
bool png_header_size(const std::string& path, int* w, int* h, int* c) {
  unsigned char b[26] = {};
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(b), sizeof b)) return false;
  if (std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) != 0 || std::memcmp(b + 12, "IHDR", 4) != 0) return false;
  auto be32 = [&](int o) { return (uint32_t(b[o]) << 24) | (uint32_t(b[o + 1]) << 16) | (uint32_t(b[o + 2]) << 8) | b[o + 3]; };
  const uint32_t width = be32(16), height = be32(20);
  if (width > uint32_t(INT32_MAX) || height > uint32_t(INT32_MAX)) return false;  // PNG's own limit is 2^31 - 1
  const int channels[] = {1, 0, 3, 3, 2, 0, 4};  // by colour type: grey, -, RGB, palette, grey+alpha, -, RGBA
  *w = int(width), *h = int(height), *c = b[25] < 7 && channels[b[25]] ? channels[b[25]] : 4;
  return true;
}

// What is wrong with an EXR's header, or "" (also for a file that is not an EXR: OpenEXR says so).
// Each attribute's value is preceded by its size, which OpenEXR allocates and clears before
// reading: a 654-byte file whose "Software" string claimed 1.95 GB took 2.5 GB and seconds. Every
// size must fit in what is left of the file; walked here before OpenEXR opens it.
std::string exr_header_problem(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  if (!f || ec) return "";
  unsigned char head[8];
  if (!f.read(reinterpret_cast<char*>(head), 8) || head[0] != 0x76 || head[1] != 0x2f || head[2] != 0x31 || head[3] != 0x01) return "";
  const bool multipart = head[5] & 0x10;  // version flags, bit 12
  auto read_string = [&](std::string& out) {  // null-terminated, at most 255 characters
    out.clear();
    for (char c; f.get(c);) {
      if (c == '\0') return true;
      if (out.size() == 255) return false;
      out += c;
    }
    return false;
  };
  for (int part = 0;; ++part) {
    int attributes = 0;
    for (std::string name, type;; ++attributes) {
      if (!read_string(name)) return "EXR header truncated or damaged (an attribute name)";
      if (name.empty()) break;  // the end of this header
      if (!read_string(type)) return "EXR header truncated or damaged (attribute " + name + ")";
      unsigned char b[4];
      if (!f.read(reinterpret_cast<char*>(b), 4)) return "EXR header truncated (attribute " + name + ")";
      const int64_t n = int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24);
      const uint64_t at = uint64_t(f.tellg());
      if (n < 0 || uint64_t(n) > size - std::min(size, at))
        return "EXR header: attribute " + name + " claims " + std::to_string(n) + " bytes, the file has " + std::to_string(size - std::min(size, at)) +
               " left (truncated, or the header lies)";
      f.seekg(std::streamoff(n), std::ios::cur);
    }
    // A single-part file has one header; a multipart file's list ends with an empty one.
    if (!multipart || attributes == 0) return "";
    if (part > 100000) return "EXR header: too many parts";
  }
}

Image read_exr(const std::string& path) {
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& h = in.header();
    Imath::Box2i dw = h.dataWindow();
    int w = dw.max.x - dw.min.x + 1, ht = dw.max.y - dw.min.y + 1;
    int nch = 0;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it) ++nch;
    check_decoded_size(path, (long long)dw.max.x - dw.min.x + 1, (long long)dw.max.y - dw.min.y + 1, nch);
    std::vector<std::string> names;
    // The opaque A our writer adds for viewers (marked by sweep:syntheticAlpha) is not data.
    const bool synthetic_alpha = h.findTypedAttribute<Imf::IntAttribute>("sweep:syntheticAlpha") != nullptr;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it)
      if (!(synthetic_alpha && std::string(it.name()) == "A")) names.push_back(it.name());
    Image img(w, ht, display_order(names));
    const size_t nc = img.channels.size(), xs = nc * sizeof(float), ys = size_t(w) * xs;
    Imf::FrameBuffer fb;
    // Slice::Make places the data window's origin at our first pixel. Computing that base pointer
    // here (data - min.x * xs - ...) mixed an int with size_t: a negative min.x wrapped the offset
    // (UBSan: pointer overflow, fuzz_image), and the pointer lies outside the array anyway.
    for (size_t c = 0; c < nc; ++c)
      fb.insert(img.channels[c], Imf::Slice::Make(Imf::FLOAT, img.data.data() + c, dw, xs, ys));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    for (auto it = h.begin(); it != h.end(); ++it) {
      std::string n = it.name();
      if (is_structural_attribute(n) || n == "sweep:syntheticAlpha") continue;
      const Imf::Attribute& a = it.attribute();
      if (auto* v = dynamic_cast<const Imf::StringAttribute*>(&a)) img.metadata[n] = v->value();
      else if (auto* v = dynamic_cast<const Imf::IntAttribute*>(&a)) img.metadata[n] = v->value();
      else if (auto* v = dynamic_cast<const Imf::FloatAttribute*>(&a)) img.metadata[n] = v->value();
      else if (auto* v = dynamic_cast<const Imf::DoubleAttribute*>(&a)) img.metadata[n] = v->value();
      else if (auto* v = dynamic_cast<const Imf::FloatVectorAttribute*>(&a)) img.metadata[n] = v->value();
      else if (auto* v = dynamic_cast<const Imf::ChromaticitiesAttribute*>(&a)) {
        const Imf::Chromaticities& c = v->value();
        img.metadata[n] = {c.red.x, c.red.y, c.green.x, c.green.y, c.blue.x, c.blue.y, c.white.x, c.white.y};
      }
    }
    return img;
  } catch (const std::bad_alloc&) {
    throw;  // not the file's fault: the CLI reports it as 'not enough memory'
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read EXR: " + e.what());
  }
}

void add_exr_metadata(Imf::Header& header, const nlohmann::json& md) {
  for (auto it = md.begin(); it != md.end(); ++it) {
    const std::string& k = it.key();
    const auto& v = it.value();
    bool numeric_array = v.is_array() && !v.empty() &&
                         std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); });
    if (k == "chromaticities" && numeric_array && v.size() == 8) {
      Imf::Chromaticities c({v[0].get<float>(), v[1].get<float>()}, {v[2].get<float>(), v[3].get<float>()},
                            {v[4].get<float>(), v[5].get<float>()}, {v[6].get<float>(), v[7].get<float>()});
      header.insert(k, Imf::ChromaticitiesAttribute(c));
    } else if (v.is_string()) header.insert(k, Imf::StringAttribute(v.get<std::string>()));
    // Numbers stay numbers: integers as int where they fit, everything else as double (exact for
    // integers up to 2^53, which is why seeds are limited to that).
    else if (v.is_number_integer() && v.get<long double>() >= INT32_MIN && v.get<long double>() <= INT32_MAX)
      header.insert(k, Imf::IntAttribute(int(v.get<long long>())));
    else if (v.is_number()) header.insert(k, Imf::DoubleAttribute(v.get<double>()));
    else if (v.is_boolean()) header.insert(k, Imf::IntAttribute(int(v.get<bool>())));
    else if (numeric_array) {
      std::vector<float> f;
      for (auto& e : v) f.push_back(e.get<float>());
      header.insert(k, Imf::FloatVectorAttribute(f));
    } else header.insert(k, Imf::StringAttribute(v.dump()));
  }
}

// ---- Everything else through the OIIO module, loaded on first use.

struct OiioModule {
  bool (*read)(const char*, Image*, std::string*) = nullptr;
  bool (*encode_rgb8)(const char*, int, int, const unsigned char*, std::vector<unsigned char>*, std::string*) = nullptr;
  bool (*render_text)(unsigned char*, int, int, int, int, const char*, int, const float*) = nullptr;  // optional
  bool (*probe)(const char*, int*, int*, int*, std::string*) = nullptr;
};

// The module and its ~260 libraries take about 420 MiB of address space, and some of their static
// initialisers (OpenImageIO's ustring table) allocate: under an address-space limit that leaves
// less, one throws bad_alloc out of dlopen's initialiser call, which nothing can catch, and the
// process aborts (seen at `prlimit --as` of 416-480 MiB). So the room is reserved and released
// first (an unbacked PROT_NONE mapping costs nothing); without it the module is not loaded and
// the command ends as any other allocation failure does.
constexpr size_t kOiioModuleAddressSpace = size_t(512) << 20;

void require_room_for_oiio_module() {
  void* p = mmap(nullptr, kOiioModuleAddressSpace, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  munmap(p, kOiioModuleAddressSpace);
}

const OiioModule& oiio() {
  static const OiioModule m = [] {
    require_room_for_oiio_module();
    // Beside libsweep.so, in the build tree and the install tree alike (renderer/install_paths.h).
    std::vector<std::string> candidates = {library_dir() + "/libsweep_oiio.so"};
    std::string errors;
    for (auto& c : candidates) {
      if (void* h = dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL)) {
        OiioModule r;
        r.read = (bool (*)(const char*, Image*, std::string*))dlsym(h, "sweep_oiio_read");
        r.encode_rgb8 = (bool (*)(const char*, int, int, const unsigned char*, std::vector<unsigned char>*, std::string*))dlsym(
            h, "sweep_oiio_encode_rgb8");
        r.render_text = (bool (*)(unsigned char*, int, int, int, int, const char*, int, const float*))dlsym(h, "sweep_oiio_render_text");
        r.probe = (bool (*)(const char*, int*, int*, int*, std::string*))dlsym(h, "sweep_oiio_probe");
        if (r.read && r.encode_rgb8 && r.probe) return r;
      }
      const char* e = dlerror();
      errors += ' ';
      errors += e ? std::string(e) : c + ": missing symbols";
      // The loader could not map the module's libraries: memory, not a broken install.
      if (e && (std::strstr(e, "failed to map segment") || std::strstr(e, "Cannot allocate memory"))) throw std::bad_alloc();
    }
    throw std::runtime_error("cannot load the OpenImageIO module libsweep_oiio.so:" + errors);
  }();
  return m;
}

bool has_exr_extension(const std::string& path) { return lowercase_extension(path) == ".exr"; }

}  // namespace

double max_image_gib() {
  if (const char* v = std::getenv("SWEEP_MAX_IMAGE_GIB"); v && *v) {
    char* end = nullptr;
    double g = std::strtod(v, &end);
    if (*end == 0 && g > 0 && std::isfinite(g)) return g;
    throw InputError(std::string("SWEEP_MAX_IMAGE_GIB: expected a number of GiB > 0, got \"") + v + "\"");
  }
  return 2.0;
}

void require_finite_result(const Image& img, const std::string& what) {
  if (std::string bad = first_nonfinite_pixel(img); !bad.empty())
    throw InputError(what + ": the result is not finite (" + bad + "): the inputs' values overflow float arithmetic; nothing written");
}

std::string first_nonfinite_pixel(const Image& img) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < img.nchannels(); ++c) {
        float v = img.at(x, y, c);
        if (!std::isfinite(v))
          return "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") of channel " + img.channels[c] + " is " +
                 (std::isnan(v) ? "NaN" : "infinite") + ": images must hold finite values";
      }
  return "";
}

Image read_image(const std::string& path) {
  if (std::string why = input_file_problem(path); !why.empty()) throw InputError(path + ": cannot read image: " + why);
  // Whatever the name: OpenImageIO finds an EXR by its magic bytes and hands it to OpenEXR too.
  if (std::string problem = exr_header_problem(path); !problem.empty()) throw InputError(path + ": " + problem);
  if (has_exr_extension(path)) return read_exr(path);
  Image img;
  std::string err;
  int pw = 0, ph = 0, pc = 0;
  // OpenImageIO's PNG reader decodes while it opens, so its probe cannot refuse a PNG header that
  // lies (a fuzzed 350-byte file claiming 20000² took 13 s and 7 s of page faults to fail): the
  // PNG header is read here instead (and OIIO's open is then not paid twice).
  if (png_header_size(path, &pw, &ph, &pc) || oiio().probe(path.c_str(), &pw, &ph, &pc, &err)) check_decoded_size(path, pw, ph, pc);
  if (!oiio().read(path.c_str(), &img, &err)) {
    for (auto& c : err) if (c == '\n' || c == '\r') c = ' ';  // OpenImageIO's messages can span lines
    while (!err.empty() && err.back() == ' ') err.pop_back();
    throw InputError(path + ": cannot read image: " + err);
  }
  return img;
}

Image read_scene_image(Params& p, const std::string& key) {
  std::string file = p.get_file(key);
  Image img;
  try {
    img = read_image(file);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {  // InputError or a codec's own exception: name scene and key
    std::string msg = e.what();
    for (auto& c : msg) if (c == '\n' || c == '\r') c = ' ';
    p.fail(key, msg);
  }
  if (img.width < 1 || img.height < 1 || img.nchannels() < 1) p.fail(key, file + ": empty image");
  if (std::string bad = first_nonfinite_pixel(img); !bad.empty()) p.fail(key, file + ": " + bad);
  return img;
}

void write_exr(const std::string& path, const Image& img, PixelType type) {
  AtomicOutput out(path);
  write_exr_contents(out, img, type, path);
  out.commit();
}

// A finite value whose half float would be ±inf.
static bool overflows_half(float v) { return std::isfinite(v) && Imath::half(v).isInfinity(); }

size_t half_overflow_count(const Image& img) {
  size_t n = 0;
  for (float v : img.data) n += overflows_half(v);
  return n;
}

std::string half_overflow_warning(const std::string& path, const Image& img) {
  const size_t n = half_overflow_count(img);
  return n ? path + ": " + std::to_string(n) + " values beyond half-float's range are stored as +-65504" : "";
}

void write_exr_contents(AtomicOutput& out, const Image& img, PixelType type, const std::string& path) {
  try {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    const bool half = type == PixelType::Half;
    for (auto& c : img.channels) header.channels().insert(c, Imf::Channel(half ? Imf::HALF : Imf::FLOAT));
    // Every EXR Sweep writes says what wrote it.
    json md = img.metadata;
    // (Always ours: a post command's input may come from another version.)
    md["software"] = std::string("sweep ") + SWEEP_VERSION;
    md["sweep:version"] = SWEEP_VERSION;
    md.erase("sweep:halfClampedValues");  // about this file's pixels only (below), never inherited
    add_exr_metadata(header, md);
    // RGB with further channels (AOVs, spectral buckets) gets an opaque A: viewers and converters
    // (oiiotool x.exr -o x.png) take the fourth channel as alpha, which would otherwise be Z or a
    // normal. One row of ones serves every row (a zero y stride).
    const bool add_alpha = img.channel_index("R") >= 0 && img.channel_index("G") >= 0 && img.channel_index("B") >= 0 &&
                           img.nchannels() > 3 && img.channel_index("A") < 0;
    if (add_alpha) {
      header.channels().insert("A", Imf::Channel(half ? Imf::HALF : Imf::FLOAT));
      // Marked, so that reading the file back (the post commands) drops it again rather than
      // treating it as data.
      header.insert("sweep:syntheticAlpha", Imf::IntAttribute(1));
    }
    const size_t nc = img.channels.size();
    std::vector<Imath::half> halves;
    Imf::FrameBuffer fb;
    if (half) {
      halves.resize(img.data.size());
      size_t clamped = 0;
      for (size_t i = 0; i < halves.size(); ++i) {
        const float v = img.data[i];
        const bool over = overflows_half(v);
        halves[i] = Imath::half(over ? std::copysign(HALF_MAX, v) : v);
        clamped += over;
      }
      if (clamped) header.insert("sweep:halfClampedValues", Imf::DoubleAttribute(double(clamped)));
      for (size_t c = 0; c < nc; ++c)
        fb.insert(img.channels[c], Imf::Slice(Imf::HALF, (char*)(halves.data() + c), nc * sizeof(Imath::half),
                                              size_t(img.width) * nc * sizeof(Imath::half)));
    } else {
      for (size_t c = 0; c < nc; ++c)
        fb.insert(img.channels[c], Imf::Slice(Imf::FLOAT, (char*)(img.data.data() + c), nc * sizeof(float),
                                              size_t(img.width) * nc * sizeof(float)));
    }
    std::vector<float> ones(add_alpha && !half ? img.width : 0, 1.f);
    std::vector<Imath::half> ones_half(add_alpha && half ? img.width : 0, Imath::half(1.f));
    if (add_alpha)
      fb.insert("A", half ? Imf::Slice(Imf::HALF, (char*)ones_half.data(), sizeof(Imath::half), 0)
                          : Imf::Slice(Imf::FLOAT, (char*)ones.data(), sizeof(float), 0));
    FdOStream stream(out.fd(), path);  // OpenEXR's messages name the user's file
    {
      Imf::OutputFile file(stream, header);
      file.setFrameBuffer(fb);
      file.writePixels(img.height);
    }  // the destructor writes the line-offset table
    stream.finish();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot write EXR: " + e.what());
  }
}

static float srgb_encode(float v) {
  v = std::clamp(v, 0.f, 1.f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

float auto_preview_exposure(const Image& rgb) {
  int r = rgb.channel_index("R"), g = rgb.channel_index("G"), b = rgb.channel_index("B");
  const bool colour = r >= 0 && g >= 0 && b >= 0;
  std::vector<float> lum;
  lum.reserve(size_t(rgb.width) * rgb.height);
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      float v = colour ? 0.2126f * rgb.at(x, y, r) + 0.7152f * rgb.at(x, y, g) + 0.0722f * rgb.at(x, y, b) : rgb.at(x, y, 0);
      if (std::isfinite(v) && v > 0) lum.push_back(v);
    }
  if (lum.empty()) return 0.f;
  size_t k = std::min(lum.size() - 1, size_t(0.99 * double(lum.size())));
  std::nth_element(lum.begin(), lum.begin() + k, lum.end());
  return std::clamp(-std::log2(lum[k]), -64.f, 64.f);
}

std::vector<unsigned char> encode_srgb8(const Image& rgb, float exposure) {
  int r = rgb.channel_index("R"), g = rgb.channel_index("G"), b = rgb.channel_index("B");
  if (r < 0 || g < 0 || b < 0) r = g = b = 0;  // grey image: replicate the first channel
  float scale = std::exp2(exposure);
  std::vector<unsigned char> px(size_t(rgb.width) * rgb.height * 3);
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      const int cs[3] = {r, g, b};
      for (int c = 0; c < 3; ++c) {
        float v = rgb.at(x, y, cs[c]) * scale;
        if (!std::isfinite(v)) v = 0;
        px[(size_t(y) * rgb.width + x) * 3 + c] = (unsigned char)std::lround(srgb_encode(v) * 255.f);
      }
    }
  return px;
}

// PNG through libpng's simplified API, in memory: the core's own encoder, so a render's preview does
// not load the OpenImageIO module (~260 libraries: 0.4-0.9 s and ~128 MB per command).
std::vector<unsigned char> encode_png_rgb8(const std::string& path, int width, int height, const std::vector<unsigned char>& px) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  img.width = png_uint_32(width);
  img.height = png_uint_32(height);
  img.format = PNG_FORMAT_RGB;
  // The bound libpng itself documents for the encoded size (raw rows plus deflate's worst case),
  // left uninitialised: a large buffer's untouched pages cost no memory.
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(img);
  std::unique_ptr<unsigned char[]> buf(new unsigned char[size]);
  if (!png_image_write_to_memory(&img, buf.get(), &size, 0, px.data(), 0, nullptr)) {
    std::string msg = img.message;
    png_image_free(&img);
    throw InputError(path + ": cannot write PNG: " + msg);
  }
  return std::vector<unsigned char>(buf.get(), buf.get() + size);
}

std::vector<unsigned char> encode_rgb8(const std::string& path, int width, int height, const std::vector<unsigned char>& px) {
  if (is_png_path(path)) return encode_png_rgb8(path, width, height, px);
  std::vector<unsigned char> bytes;
  std::string err;
  if (!oiio().encode_rgb8(path.c_str(), width, height, px.data(), &bytes, &err))
    throw InputError(path + ": cannot write PNG: " + err);
  return bytes;
}

void write_rgb8(const std::string& path, int width, int height, const std::vector<unsigned char>& px) {
  auto bytes = encode_rgb8(path, width, height, px);
  write_bytes_file(path, bytes.data(), bytes.size());
}

std::vector<unsigned char> encode_png_preview(const std::string& path, const Image& rgb, float exposure) {
  return encode_rgb8(path, rgb.width, rgb.height, encode_srgb8(rgb, exposure));
}

void write_png_preview(const std::string& path, const Image& rgb, float exposure) {
  auto bytes = encode_png_preview(path, rgb, exposure);
  write_bytes_file(path, bytes.data(), bytes.size());
}

bool draw_text(std::vector<unsigned char>& px, int width, int height, int x, int y, const std::string& text, int size,
               const float colour[3]) {
  auto fn = oiio().render_text;
  return fn && fn(px.data(), width, height, x, y, text.c_str(), size, colour);
}

void write_file_contents(AtomicOutput& out, const void* data, size_t size, const std::string& path) {
  const int fd = out.fd();
  const char* p = static_cast<const char*>(data);
  size_t left = size;
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(path + ": cannot write: " + std::strerror(n < 0 ? errno : ENOSPC));
    p += n;
    left -= size_t(n);
  }
}

void write_bytes_file(const std::string& path, const void* data, size_t size) {
  AtomicOutput out(path);
  write_file_contents(out, data, size, path);
  out.commit();  // fsyncs before the rename
}

void write_text_file(const std::string& path, const std::string& text) {
  write_bytes_file(path, text.data(), text.size());
}

void load_image_module() { oiio(); }

}  // namespace sweep
