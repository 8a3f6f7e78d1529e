// Float images with named channels and header metadata, read and written through OpenImageIO (EXR
// through OpenEXR, and PNG writes through libpng, without the OpenImageIO module).
// Every write goes to a temporary file beside the target and is renamed when complete, so a failed
// or interrupted command never leaves a partial output under the requested name.
#pragma once
#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sweep {

struct Image {
  int width = 0, height = 0;
  std::vector<std::string> channels;  // e.g. {"R","G","B"} or {"Y"}
  std::vector<float> data;            // interleaved, row-major, top row first
  // Header attributes: strings, integers and floats become typed EXR attributes; anything else
  // is stored as its JSON text. Keys are written as given ("sweep:spp", "sweep:camera.A" ...).
  nlohmann::json metadata = nlohmann::json::object();

  Image() = default;
  Image(int w, int h, std::vector<std::string> ch)
      : width(w), height(h), channels(std::move(ch)), data(size_t(w) * h * channels.size(), 0.f) {}
  int nchannels() const { return int(channels.size()); }
  float& at(int x, int y, int c) { return data[(size_t(y) * width + x) * channels.size() + c]; }
  float at(int x, int y, int c) const { return data[(size_t(y) * width + x) * channels.size() + c]; }
  // Index of a channel by name, or -1. OpenEXR sorts channels, so always look them up by name.
  int channel_index(const std::string& name) const;
  // One channel as a plane (width*height floats).
  std::vector<float> plane(int c) const;
  void set_plane(int c, const std::vector<float>& p);
};

enum class PixelType { Float, Half };

// Reads any format OIIO knows (EXR, PNG, JPEG, ...); 8-bit formats are converted to [0,1] floats
// with no colour transform. Throws InputError naming the file on failure.
// Refuses, from the header and before decoding, an image whose float data would exceed
// max_image_gib().
Image read_image(const std::string& path);
// The decoded-size limit of read_image in GiB: SWEEP_MAX_IMAGE_GIB, default 2 (a 16384² RGBA float
// image is 4 GiB; FFT-based post-processing needs several times its input).
double max_image_gib();
// Loads the OpenImageIO module now (it is otherwise loaded on first use): a command that will write
// a JPEG preview after a long, memory-hungry render maps its ~260 libraries before it allocates.
void load_image_module();
// The file name's extension in lower case (".exr", ".png"; "" if it has none).
std::string lowercase_extension(const std::string& path);
// True if `path` names a PNG: PNG previews are encoded by the core (libpng), without the module.
bool is_png_path(const std::string& path);
// True for the formats that store linear values (EXR, HDR, PFM): an image texture's default
// encoding, in Sweep's scenes and in pbrt-v4's (where every other format is taken as sRGB).
bool stores_linear_values(const std::string& path);
// "" if every value is finite, else a message naming the first non-finite pixel and channel.
std::string first_nonfinite_pixel(const Image& img);
// A computed result must be as finite as its inputs were: values that are each finite (3e38, a
// noise sigma of 1e300) can overflow float arithmetic together, and a NaN or infinite image would
// be refused as an input by the next command. Throws an InputError naming `what` (the output it
// was for) and the first bad pixel. Shared by the post commands, the Python module and datasets.
void require_finite_result(const Image& img, const std::string& what);
class Params;
// The image a scene names at `key` (resolved against the scene's folder): every failure, a
// missing, corrupt or empty file, is an InputError naming the scene file and the JSON path.
Image read_scene_image(Params& p, const std::string& key);
// EXR with the image's channels and metadata, ZIP compression.
void write_exr(const std::string& path, const Image& img, PixelType type = PixelType::Float);
// Finite values that would become ±inf as half floats (|v| ≥ 65520): a half EXR stores them as
// ±65504, half's largest value, and says how many in its header (sweep:halfClampedValues), so a
// bright light does not turn into inf (and a deconvolution of it into NaN). Callers warn.
size_t half_overflow_count(const Image& img);
// The warning for them, "path: N values beyond half-float's range are stored as +-65504", or "".
std::string half_overflow_warning(const std::string& path, const Image& img);
class AtomicOutput;
// The same into an AtomicOutput's temporary, through its descriptor (not renamed here); errors
// name `path`.
void write_exr_contents(AtomicOutput& out, const Image& img, PixelType type, const std::string& path);
// 8-bit sRGB PNG preview of an RGB image: multiplied by 2^exposure, then the sRGB transfer curve,
// clamped to [0,1] (no other tone curve, so a preview pixel equals the display-referred EXR value).
void write_png_preview(const std::string& path, const Image& rgb, float exposure = 0.f);
// That preview's file bytes (the format `path`'s extension names), encoded in memory: written with
// write_file_contents, so a full disk is an error rather than a truncated file.
std::vector<unsigned char> encode_png_preview(const std::string& path, const Image& rgb, float exposure = 0.f);
// The same encoding into interleaved 8-bit RGB, and an atomic PNG (or JPEG, by extension) of such a
// buffer: for figures composed in memory (the contact sheet of `sweep compare`).
std::vector<unsigned char> encode_srgb8(const Image& rgb, float exposure = 0.f);
void write_rgb8(const std::string& path, int width, int height, const std::vector<unsigned char>& px);
// Text into an 8-bit RGB buffer with its baseline-left at (x, y), `size` px high, by OpenImageIO's
// text renderer and the DejaVu Sans font (Debian's fonts-dejavu-core); false (nothing drawn) when
// no font is found.
bool draw_text(std::vector<unsigned char>& px, int width, int height, int x, int y, const std::string& text, int size,
               const float colour[3]);
// The exposure (stops) that maps the 99th percentile of the image's positive, finite luminances to
// 1, clamped to [-64, 64]; 0 for an image with no positive pixel. Percentile of the *positive*
// pixels, so that a point source on black (a PSF render) is visible, not a black PNG.
float auto_preview_exposure(const Image& rgb);

// A temporary path beside `final_path` (same extension, so the format is chosen the same way).
// commit() renames it onto the final path; destruction without commit removes the temporary.
// An output must be writable where it is asked for: its folder must exist. Checked by every
// command before it computes anything. An empty path (an optional output not asked for) passes.
void require_output_directory(const std::string& path, const std::string& flag);
// The one rule for output names, in every command: the folder must exist, and the name's
// extension, compared without regard to case, must be one of `extensions` (".exr" where the
// command writes EXR data), so that a name never claims one format while the bytes are another.
// The message names the flag, the path and the extensions allowed. An empty path passes.
void require_output_file(const std::string& path, const std::string& flag, std::initializer_list<const char*> extensions);

// SIGINT, SIGTERM and SIGHUP remove every AtomicOutput temporary and TemporaryFolder still open,
// print one line and exit 130 / 143 / 129, so an interrupted command leaves neither a partial
// output nor a stray temporary. SIGXFSZ is ignored, so a file-size limit is a write error (EFBIG).
// Installed by the CLI (a library user keeps its own handlers).
void remove_temporaries_on_signals();

// A folder of files written one by one and renamed into place when all are complete (a dataset
// item): created empty here, removed with its files by the destructor, or by SIGINT / SIGTERM,
// unless keep() was called (after the rename). Flat: a signal removes files, not subfolders.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(std::string path);
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::string& path() const { return path_; }
  void keep();  // it is no longer a temporary (renamed away, or adopted)

 private:
  std::string path_;
  int slot_ = -1;
  bool kept_ = false;
};

class AtomicOutput {
 public:
  explicit AtomicOutput(std::string final_path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  const std::string& temp_path() const { return temp_; }
  // The temporary, open for writing since its exclusive creation: writers use it rather than
  // reopening temp_path() by name, which a swapped name could redirect.
  int fd() const { return fd_; }
  // fsyncs the temporary, checks that its name still leads to the file created (not a planted
  // replacement), and renames it to the final path.
  void commit();

 private:
  std::string final_, temp_;
  int fd_ = -1;
  bool committed_ = false;
  int slot_ = -1;  // its place in the signal handler's list of temporaries
};

// Writes `size` bytes to an AtomicOutput's temporary through its descriptor, every write checked;
// errors name `path`. Not renamed here.
void write_file_contents(AtomicOutput& out, const void* data, size_t size, const std::string& path);
// A file written through an AtomicOutput with every write checked and fsync'd before the rename:
// complete or not there (a full disk is an InputError, the old file intact).
void write_bytes_file(const std::string& path, const void* data, size_t size);
// A text file (CSV, JSON), as write_bytes_file.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace sweep
