// pbrt-v4 shapes (src/pbrt/shapes.cpp) as Sweep shapes in object space; the translator adds the
// transform. Orientation follows pbrt: a triangle's normal is (p1 − p0) × (p2 − p0) in object space,
// flipped by ReverseOrientation, unless the mesh has normals N, which then decide the side
// (Triangle::Sample/InteractionFromIntersection). Sweep keeps object-space orientation under
// mirroring transforms (renderer/shape.cpp) as pbrt does, so only those two rules remain.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "renderer/pbrt/report.h"
#include "renderer/pbrt/transform.h"
#include "renderer/pbrt/translate_internal.h"

namespace sweep::pbrt {

struct ShapeRecord {
  nlohmann::json shape;     // Sweep shape, object space
  Mat4 M[2];                // world from object at the start and end transform times
  nlohmann::json material;  // inline material or a name
  nlohmann::json emission;  // null when not an area light
  std::string type;         // pbrt shape name, for object names
  Loc loc;
};

struct ShapeContext {
  bool reverse;
  const TextureTable& tex;
  const ImportOptions& opts;
};

// Zero or more Sweep shapes (a bilinear mesh of parallelograms gives one quad each).
std::vector<nlohmann::json> translate_shape(Args& a, const std::string& type, const ShapeContext& c);

// A PLY file's triangles (binary little/big endian or ASCII; quads split into two triangles),
// positions and optional normals and uvs, bounded and checked like every input.
struct PlyMesh {
  std::vector<double> P, N, uv;
  std::vector<long long> indices;
};
PlyMesh read_ply(const std::string& path, const Loc& at);

}  // namespace sweep::pbrt
