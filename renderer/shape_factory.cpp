// Scene-file shapes:
//   {"type": "sphere", "center": [x,y,z], "radius": r}
//   {"type": "disc", "center": [...], "normal": [...], "radius": r}
//   {"type": "quad", "corner": [...], "edge1": [...], "edge2": [...]}   normal = edge1 × edge2
//   {"type": "obj", "file": "mesh.obj"}                                   via tinyobjloader
//   {"type": "mesh", "positions": [x,y,z, ...], "indices": [i,j,k, ...]}  inline triangles
#include <tiny_obj_loader.h>

#include "renderer/shape.h"

namespace sweep {

std::shared_ptr<TriangleMesh> load_obj(const std::string& path, const std::string& where) {
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig cfg;
  cfg.triangulate = true;
  if (!reader.ParseFromFile(path, cfg)) {
    std::string msg = reader.Error();
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == '\r')) msg.pop_back();
    for (auto& c : msg) if (c == '\n') c = ' ';
    throw InputError(where + ": cannot read OBJ " + path + ": " + msg);
  }
  const auto& attrib = reader.GetAttrib();
  auto mesh = std::make_shared<TriangleMesh>();
  // OBJ indexes positions, normals and uvs separately; emit one vertex per distinct corner.
  bool has_n = !attrib.normals.empty(), has_uv = !attrib.texcoords.empty();
  for (const auto& shape : reader.GetShapes()) {
    for (const auto& idx : shape.mesh.indices) {
      if (idx.vertex_index < 0) throw InputError(where + ": " + path + ": face without a vertex index");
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
  if (mesh->indices.empty()) throw InputError(where + ": " + path + ": OBJ has no triangles");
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
    out = load_obj(p.get_file("file"), p.path_of("file"));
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
