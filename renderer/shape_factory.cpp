// Scene-file shapes:
//   {"type": "sphere", "center": [x,y,z], "radius": r}
//   {"type": "disc", "center": [...], "normal": [...], "radius": r}
//   {"type": "quad", "corner": [...], "edge1": [...], "edge2": [...]}   normal = edge1 × edge2
//   {"type": "obj", "file": "mesh.obj"}                                   via tinyobjloader
//   {"type": "mesh", "positions": [x,y,z, ...], "indices": [i,j,k, ...]}  inline triangles
#include <tiny_obj_loader.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "renderer/error.h"
#include "renderer/input_file.h"
#include "renderer/shape.h"

namespace sweep {
namespace {

// tinyobjloader reads a number it cannot parse ("nan", "inf", "1,5", "abc") as 0 without a word,
// so a corrupt vertex would silently move to the origin. Every number of a `v` or `vt` line is
// checked here first: it must be a decimal number (an optional sign, digits, a point, an
// exponent) that is finite as a float. Normals are left alone: exporters write `vn nan nan nan`
// for degenerate faces, and the zero normal tinyobjloader makes of it falls back to the face's own.
// Lines end at \n, \r or \r\n, as tinyobjloader's do. Returns "" or the first problem, with its line.
std::string obj_number_problem(const std::string& text) {
  size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    size_t end = text.find_first_of("\r\n", pos);
    if (end == std::string::npos) end = text.size();
    ++line_no;
    std::string_view line(text.data() + pos, end - pos);
    pos = end + (text.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    if (size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    // The next whitespace-separated word of the line ("" at its end).
    size_t i = 0;
    auto next_word = [&] {
      auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; };
      while (i < line.size() && is_space(line[i])) ++i;
      const size_t start = i;
      while (i < line.size() && !is_space(line[i])) ++i;
      return line.substr(start, i - start);
    };
    const std::string_view keyword = next_word();
    if (keyword != "v" && keyword != "vt") continue;
    for (std::string_view token; !(token = next_word()).empty();) {
      std::string_view digits = token;
      if (!digits.empty() && (digits[0] == '+' || digits[0] == '-')) digits.remove_prefix(1);
      // from_chars also reads "nan" and "inf": a digit or a point must lead.
      const bool numeric = !digits.empty() && (std::isdigit(static_cast<unsigned char>(digits[0])) || digits[0] == '.');
      double value = 0;
      auto [end_ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, std::chars_format::general);
      bool ok = numeric && end_ptr == digits.data() + digits.size();
      if (ok && ec == std::errc::result_out_of_range) {
        // 1e-400 underflows to 0 (fine); 1e400 overflows (not). strtod tells them apart.
        value = std::strtod(std::string(digits).c_str(), nullptr);
      } else if (ec != std::errc()) {
        ok = false;
      }
      // As the float the mesh stores: 3.4028235e38 (FLT_MAX's shortest form) rounds to FLT_MAX.
      if (!ok || !std::isfinite(float(value)))
        return "line " + std::to_string(line_no) + ": '" + std::string(token.substr(0, 40)) + "' is not a finite number";
    }
  }
  return "";
}

}  // namespace

// Errors name the scene file and the JSON path of "file" (p.fail), then the OBJ and its problem.
std::shared_ptr<TriangleMesh> load_obj(const std::string& path, const Params& p) {
  auto fail = [&](const std::string& msg) { p.fail("file", path + ": " + msg); };
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig cfg;
  cfg.triangulate = true;
  // The OBJ is read as hostile input (a regular file, bounded); its `mtllib` is never opened, since
  // the scene gives the material: tinyobjloader would open whatever it names (/dev/zero grows
  // without bound, a FIFO or /proc/kmsg blocks forever).
  std::string text;
  try {
    text = read_text_input(path, "OBJ", kMaxMeshInputBytes);
  } catch (const InputError& e) {
    p.fail("file", e.what());
  }
  if (std::string problem = obj_number_problem(text); !problem.empty()) fail(problem);
  if (!reader.ParseFromString(text, std::string(), cfg)) {
    std::string msg = reader.Error();
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == '\r')) msg.pop_back();
    for (auto& c : msg) if (c == '\n') c = ' ';
    fail("cannot read OBJ: " + msg);
  }
  const auto& attrib = reader.GetAttrib();
  for (float v : attrib.vertices)
    if (!std::isfinite(v)) fail("a vertex coordinate is not finite");
  // tinyobjloader only warns about indices past the end of a list: check every one here.
  const size_t n_v = attrib.vertices.size() / 3, n_n = attrib.normals.size() / 3, n_t = attrib.texcoords.size() / 2;
  auto mesh = std::make_shared<TriangleMesh>();
  // OBJ indexes positions, normals and uvs separately; emit one vertex per distinct corner.
  bool has_n = !attrib.normals.empty(), has_uv = !attrib.texcoords.empty();
  for (const auto& shape : reader.GetShapes()) {
    for (const auto& idx : shape.mesh.indices) {
      if (idx.vertex_index < 0) fail("face without a vertex index");
      if (size_t(idx.vertex_index) >= n_v) fail("face refers to vertex " + std::to_string(idx.vertex_index + 1) + " of " + std::to_string(n_v));
      if (idx.normal_index >= 0 && size_t(idx.normal_index) >= n_n)
        fail("face refers to normal " + std::to_string(idx.normal_index + 1) + " of " + std::to_string(n_n));
      if (idx.texcoord_index >= 0 && size_t(idx.texcoord_index) >= n_t)
        fail("face refers to texture coordinate " + std::to_string(idx.texcoord_index + 1) + " of " + std::to_string(n_t));
      mesh->positions.push_back({attrib.vertices[3 * idx.vertex_index], attrib.vertices[3 * idx.vertex_index + 1],
                                 attrib.vertices[3 * idx.vertex_index + 2]});
      if (has_n) {
        mesh->normals.push_back(idx.normal_index >= 0
                                    ? Vec3{attrib.normals[3 * idx.normal_index], attrib.normals[3 * idx.normal_index + 1],
                                           attrib.normals[3 * idx.normal_index + 2]}
                                    : Vec3{0, 0, 0});
      }
      if (has_uv) {
        mesh->uvs.push_back(idx.texcoord_index >= 0 ? Vec2{attrib.texcoords[2 * idx.texcoord_index],
                                                           attrib.texcoords[2 * idx.texcoord_index + 1]}
                                                    : Vec2{0, 0});
      }
      mesh->indices.push_back(uint32_t(mesh->indices.size()));
    }
  }
  if (mesh->indices.empty()) fail("OBJ has no triangles");
  return mesh;
}

ShapePtr make_shape(Params& p) {
  std::string type = p.get_enum("type", {"sphere", "disc", "quad", "rectangle", "obj", "mesh"});
  ShapePtr out;
  if (type == "sphere") {
    auto s = std::make_shared<Sphere>();
    s->center = p.get_vec3("center", Vec3{0, 0, 0});
    s->radius = p.get_float("radius", 1.0, Range::positive());
    out = s;
  } else if (type == "disc") {
    auto s = std::make_shared<Disc>();
    s->center = p.get_vec3("center", Vec3{0, 0, 0});
    Vec3 n = p.get_vec3("normal", Vec3{0, 0, 1});
    if (length(n) == 0) p.fail("normal", "must be non-zero");
    s->normal = normalize(n);
    s->radius = p.get_float("radius", 1.0, Range::positive());
    out = s;
  } else if (type == "quad" || type == "rectangle") {
    Vec3 c = p.get_vec3("corner"), e1 = p.get_vec3("edge1"), e2 = p.get_vec3("edge2");
    if (length(cross(e1, e2)) == 0) p.fail("edge2", "edges are parallel or zero: the quad has no area");
    out = make_quad(c, e1, e2);
  } else if (type == "obj") {
    out = load_obj(p.get_file("file"), p);
  } else {
    auto m = std::make_shared<TriangleMesh>();
    auto pos = p.get_numbers("positions", 9);
    if (pos.size() % 3) p.fail("positions", "needs a multiple of 3 numbers");
    for (size_t i = 0; i < pos.size(); i += 3) m->positions.push_back({float(pos[i]), float(pos[i + 1]), float(pos[i + 2])});
    auto idx = p.get_numbers("indices", 3);
    if (idx.size() % 3) p.fail("indices", "needs a multiple of 3 numbers");
    for (double v : idx) {
      if (v < 0 || v >= double(m->positions.size()) || v != std::floor(v))
        p.fail("indices", "index " + std::to_string(v) + " is not a vertex");
      m->indices.push_back(uint32_t(v));
    }
    out = m;
  }
  p.check_unused();
  return out;
}

}  // namespace sweep
