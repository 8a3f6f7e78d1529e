// A small PLY reader for plymesh (pbrt-v4 reads PLY through rply, src/pbrt/util/mesh.cpp): the
// header's vertex element (x y z, optional nx ny nz and u v / s t / texture_u texture_v) and face
// element (a list property vertex_indices or vertex_index of triangles or quads; quads split along
// v0-v2 as pbrt does), ASCII or binary of either byte order. Other elements and properties are
// skipped by size. Counts are checked against the file's size before anything is allocated.
#include <cstdint>
#include <cstring>
#include <sstream>

#include "renderer/error.h"
#include "renderer/input_file.h"
#include "renderer/pbrt/shapes.h"

namespace sweep::pbrt {
namespace {

struct Prop {
  std::string name, type, count_type;  // count_type non-empty: a list
};
struct Element {
  std::string name;
  long long count = 0;
  std::vector<Prop> props;
};

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

class Reader {
 public:
  Reader(const std::string& data, size_t pos, int format, const std::string& file) : d_(data), pos_(pos), format_(format), file_(file) {}
  double value(const std::string& t) {
    if (format_ == 0) {
      // ASCII: the next whitespace-separated number.
      while (pos_ < d_.size() && std::isspace((unsigned char)d_[pos_])) ++pos_;
      size_t start = pos_;
      while (pos_ < d_.size() && !std::isspace((unsigned char)d_[pos_])) ++pos_;
      if (start == pos_) fail("ends early");
      std::string tok = d_.substr(start, pos_ - start);
      char* end = nullptr;
      double v = std::strtod(tok.c_str(), &end);
      if (*end || !std::isfinite(v)) fail("bad number \"" + tok.substr(0, 20) + "\"");
      return v;
    }
    int n = type_size(t);
    if (pos_ + n > d_.size()) fail("ends early");
    // Assemble the bytes into a little-endian integer whatever the file's order, then reinterpret.
    uint64_t u = 0;
    for (int i = 0; i < n; ++i) {
      uint64_t byte = (unsigned char)d_[pos_ + (format_ == 1 ? i : n - 1 - i)];
      u |= byte << (8 * i);
    }
    pos_ += n;
    unsigned char b[8];
    std::memcpy(b, &u, 8);
    double v;
    if (t == "char" || t == "int8") v = int8_t(b[0]);
    else if (t == "uchar" || t == "uint8") v = b[0];
    else if (t == "short" || t == "int16") { int16_t x; std::memcpy(&x, b, 2); v = x; }
    else if (t == "ushort" || t == "uint16") { uint16_t x; std::memcpy(&x, b, 2); v = x; }
    else if (t == "int" || t == "int32") { int32_t x; std::memcpy(&x, b, 4); v = x; }
    else if (t == "uint" || t == "uint32") { uint32_t x; std::memcpy(&x, b, 4); v = x; }
    else if (t == "float" || t == "float32") { float x; std::memcpy(&x, b, 4); v = x; }
    else { double x; std::memcpy(&x, b, 8); v = x; }
    if (!std::isfinite(v)) fail("non-finite value");
    return v;
  }
  [[noreturn]] void fail(const std::string& m) { throw InputError(file_ + ": PLY " + m); }

 private:
  const std::string& d_;
  size_t pos_;
  int format_;  // 0 ascii, 1 little endian, 2 big endian
  const std::string& file_;
};

}  // namespace

PlyMesh read_ply(const std::string& path, const Loc& at) {
  std::string data;
  try {
    data = read_text_input(path, "PLY mesh", size_t(1) << 30);
    if (data.compare(0, 4, "ply\n") != 0 && data.compare(0, 5, "ply\r\n") != 0) throw InputError(path + ": not a PLY file");
    size_t end = data.find("end_header");
    if (end == std::string::npos || end > (size_t(1) << 16)) throw InputError(path + ": PLY header without end_header");
    size_t body = data.find('\n', end);
    if (body == std::string::npos) throw InputError(path + ": PLY header without end_header");
    ++body;
    std::istringstream hs(data.substr(0, end));
    std::string line;
    int format = -1;
    std::vector<Element> els;
    while (std::getline(hs, line)) {
      std::istringstream ls(line);
      std::string w;
      ls >> w;
      if (w == "format") {
        std::string f;
        ls >> f;
        format = f == "ascii" ? 0 : f == "binary_little_endian" ? 1 : f == "binary_big_endian" ? 2 : -1;
        if (format < 0) throw InputError(path + ": PLY format \"" + f + "\" unknown");
      } else if (w == "element") {
        Element e;
        ls >> e.name >> e.count;
        if (!ls || e.count < 0 || e.count > (long long)data.size()) throw InputError(path + ": PLY element count out of range");
        els.push_back(e);
      } else if (w == "property") {
        if (els.empty()) throw InputError(path + ": PLY property before any element");
        Prop p;
        std::string t;
        ls >> t;
        if (t == "list") ls >> p.count_type >> p.type >> p.name;
        else p.type = t, ls >> p.name;
        if (!ls || type_size(p.type) == 0 || (!p.count_type.empty() && type_size(p.count_type) == 0))
          throw InputError(path + ": PLY property \"" + line + "\" not understood");
        els.back().props.push_back(p);
      }
    }
    if (format < 0) throw InputError(path + ": PLY without a format line");
    Reader r(data, body, format, path);
    PlyMesh m;
    for (const Element& e : els) {
      if (e.name == "vertex") {
        int ix[8];
        const char* names[8] = {"x", "y", "z", "nx", "ny", "nz", "u", "v"};
        for (int k = 0; k < 8; ++k) {
          ix[k] = -1;
          for (size_t j = 0; j < e.props.size(); ++j) {
            const std::string& n = e.props[j].name;
            if (n == names[k] || (k == 6 && (n == "s" || n == "texture_u" || n == "texture_s")) ||
                (k == 7 && (n == "t" || n == "texture_v" || n == "texture_t")))
              ix[k] = int(j);
          }
        }
        if (ix[0] < 0 || ix[1] < 0 || ix[2] < 0) throw InputError(path + ": PLY vertices without x, y, z");
        bool normals = ix[3] >= 0 && ix[4] >= 0 && ix[5] >= 0, uvs = ix[6] >= 0 && ix[7] >= 0;
        std::vector<double> row(e.props.size());
        for (long long i = 0; i < e.count; ++i) {
          for (size_t j = 0; j < e.props.size(); ++j) {
            if (!e.props[j].count_type.empty()) {
              long long n = (long long)r.value(e.props[j].count_type);
              for (long long q = 0; q < n; ++q) r.value(e.props[j].type);
              row[j] = 0;
            } else {
              row[j] = r.value(e.props[j].type);
            }
          }
          for (int k = 0; k < 3; ++k) m.P.push_back(row[ix[k]]);
          if (normals) for (int k = 3; k < 6; ++k) m.N.push_back(row[ix[k]]);
          if (uvs) for (int k = 6; k < 8; ++k) m.uv.push_back(row[ix[k]]);
        }
      } else if (e.name == "face") {
        for (long long i = 0; i < e.count; ++i) {
          for (const Prop& p : e.props) {
            if (p.count_type.empty()) {
              r.value(p.type);
              continue;
            }
            long long n = (long long)r.value(p.count_type);
            if (n < 0 || n > 1 << 20) r.fail("face list length out of range");
            std::vector<long long> v(n);
            for (long long q = 0; q < n; ++q) v[q] = (long long)r.value(p.type);
            if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
            if (n == 3) m.indices.insert(m.indices.end(), {v[0], v[1], v[2]});
            else if (n == 4) m.indices.insert(m.indices.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
            else r.fail("faces must be triangles or quads");
          }
        }
      } else {
        for (long long i = 0; i < e.count; ++i)
          for (const Prop& p : e.props) {
            long long n = p.count_type.empty() ? 1 : (long long)r.value(p.count_type);
            if (n < 0 || n > 1 << 20) r.fail("list length out of range");
            for (long long q = 0; q < n; ++q) r.value(p.type);
          }
      }
    }
    if (m.P.empty()) throw InputError(path + ": PLY without vertices");
    return m;
  } catch (const InputError& e) {
    fail_at(at, e.what());
  }
}

}  // namespace sweep::pbrt
