#include <algorithm>
#include <cmath>
#include <filesystem>

#include "renderer/pbrt/shapes.h"

namespace sweep::pbrt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct V3 {
  double x, y, z;
};
V3 at(const std::vector<double>& P, long long i) { return {P[3 * i], P[3 * i + 1], P[3 * i + 2]}; }
V3 sub(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double len(V3 a) { return std::sqrt(dot(a, a)); }
json vj(V3 a) { return {a.x, a.y, a.z}; }

// Triangles with pbrt's orientation rules applied to the index order.
json mesh(Args& a, std::vector<double> P, std::vector<long long> idx, const std::vector<double>& N, const ShapeContext& c,
          const char* what) {
  if (P.empty() || P.size() % 3) a.fail("P", "needs points");
  const long long nv = (long long)P.size() / 3;
  if (idx.empty()) {
    if (nv != 3) a.fail("indices", std::string(what) + " without indices needs exactly three points");
    idx = {0, 1, 2};
  }
  if (idx.size() % 3) a.fail("indices", "needs a multiple of 3 indices");
  for (long long i : idx)
    if (i < 0 || i >= nv) a.fail("indices", "index " + std::to_string(i) + " outside the " + std::to_string(nv) + " points");
  if (!N.empty() && N.size() != P.size()) a.fail("N", "needs one normal per point");
  bool smooth = false;
  for (size_t t = 0; t < idx.size(); t += 3) {
    V3 p0 = at(P, idx[t]), p1 = at(P, idx[t + 1]), p2 = at(P, idx[t + 2]);
    V3 n = cross(sub(p1, p0), sub(p2, p0));
    bool flip = c.reverse;
    if (!N.empty()) {
      V3 ns{0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        V3 v = at(N, idx[t + k]);
        ns = {ns.x + v.x, ns.y + v.y, ns.z + v.z};
        double ln = len(v), lf = len(n);
        if (ln > 0 && lf > 0 && std::fabs(std::fabs(dot(v, n)) / (ln * lf) - 1) > 1e-5) smooth = true;
      }
      flip = dot(ns, n) < 0;  // N decides the side (pbrt's FaceForward(n, ns))
    }
    if (flip) std::swap(idx[t + 1], idx[t + 2]);
  }
  if (!N.empty()) {
    if (smooth) a.note("N", Status::Approximated, "interpolated shading normals dropped (flat shading); N sets the side");
    else a.note("N", Status::Translated, "face normals: they set the side");
    if (c.reverse) a.note("N", smooth ? Status::Approximated : Status::Translated, "N sets the side (pbrt ignores ReverseOrientation then)");
  }
  json pos = json::array(), ind = json::array();
  for (double x : P) pos.push_back(x);
  for (long long i : idx) ind.push_back(i);
  return {{"type", "mesh"}, {"positions", pos}, {"indices", ind}};
}

// A parallelogram p00, p10, p01, p11 (pbrt's bilinear patch vertex order) as a Sweep quad with
// u along p10 − p00 and v along p01 − p00, as pbrt's patch parameterises it.
std::optional<json> parallelogram(V3 p00, V3 p10, V3 p01, V3 p11, bool reverse) {
  V3 e1 = sub(p10, p00), e2 = sub(p01, p00);
  V3 guess{p10.x + e2.x, p10.y + e2.y, p10.z + e2.z};
  double scale = std::max({len(e1), len(e2), 1e-30});
  if (len(sub(guess, p11)) > 1e-6 * scale || len(cross(e1, e2)) == 0) return std::nullopt;
  if (reverse) {
    // Sweep's quad normal is edge1 × edge2: swapping the edges flips it (and transposes the uv).
    return json{{"type", "quad"}, {"corner", vj(p00)}, {"edge1", vj(e2)}, {"edge2", vj(e1)}};
  }
  return json{{"type", "quad"}, {"corner", vj(p00)}, {"edge1", vj(e1)}, {"edge2", vj(e2)}};
}

}  // namespace

std::vector<json> translate_shape(Args& a, const std::string& type, const ShapeContext& c) {
  std::vector<json> out;
  if (type == "sphere") {
    double r = a.get_float("radius", 1);
    if (!(r > 0)) a.fail("radius", "must be > 0");
    double zmin = a.get_float("zmin", -r), zmax = a.get_float("zmax", r), phimax = a.get_float("phimax", 360);
    if (zmin > -r || zmax < r || phimax < 360) a.directive_status(Status::Approximated, "a partial sphere as the whole sphere");
    if (c.reverse) a.directive_status(Status::Approximated, "ReverseOrientation on a sphere: Sweep's spheres face outwards");
    out.push_back({{"type", "sphere"}, {"center", {0, 0, 0}}, {"radius", r}});
  } else if (type == "disk") {
    double h = a.get_float("height", 0), r = a.get_float("radius", 1);
    if (!(r > 0)) a.fail("radius", "must be > 0");
    if (a.get_float("innerradius", 0) > 0) a.note("innerradius", Status::Approximated, "an annulus as the full disc");
    if (a.get_float("phimax", 360) < 360) a.note("phimax", Status::Approximated, "a sector as the full disc");
    out.push_back({{"type", "disc"}, {"center", {0, 0, h}}, {"normal", {0, 0, c.reverse ? -1 : 1}}, {"radius", r}});
  } else if (type == "trianglemesh" || type == "loopsubdiv" || type == "plymesh") {
    std::vector<double> P, N, uv;
    std::vector<long long> idx;
    if (type == "plymesh") {
      std::string file = a.get_string("filename", "");
      if (file.empty()) a.fail("filename", "plymesh needs a filename");
      fs::path p(file);
      if (p.is_relative()) p = fs::path(a.directive().folder) / p;
      PlyMesh m = read_ply(p.string(), a.find("filename")->loc);
      P = std::move(m.P), N = std::move(m.N), uv = std::move(m.uv), idx = std::move(m.indices);
      for (const char* q : {"displacement", "edgelength"})
        if (a.has(q)) a.note(q, Status::Ignored, "no displacement");
    } else {
      P = a.get_numbers("P");
      for (double i : a.get_numbers("indices")) idx.push_back((long long)i);
      N = a.get_numbers("N");
      uv = a.get_numbers("uv");
    }
    if (type == "loopsubdiv") {
      a.directive_status(Status::Approximated, "Loop subdivision surface rendered as its control mesh");
      if (a.has("levels")) a.note("levels", Status::Approximated, "no subdivision: the control mesh");
    }
    if (a.has("S")) a.note("S", Status::Ignored, "shading tangents are not used");
    if (a.has("faceIndices")) a.note("faceIndices", Status::Ignored, "face indices are only for ptex");
    // A textured parallelogram of two triangles with the unit square's uvs is exactly a Sweep quad.
    // Only for valid indices and normals: anything else goes on to mesh(), which says what is wrong
    // (libFuzzer found an index of 9 read out of bounds here).
    const bool valid = std::all_of(idx.begin(), idx.end(), [](long long i) { return i >= 0 && i < 4; }) && (N.empty() || N.size() == 12);
    if (P.size() == 12 && idx.size() == 6 && uv.size() == 8 && valid) {
      int corner[4] = {-1, -1, -1, -1};  // vertex at uv (0,0), (1,0), (0,1), (1,1)
      for (int v = 0; v < 4; ++v) {
        int k = int(uv[2 * v] == 1) + 2 * int(uv[2 * v + 1] == 1);
        bool unit = (uv[2 * v] == 0 || uv[2 * v] == 1) && (uv[2 * v + 1] == 0 || uv[2 * v + 1] == 1);
        if (unit) corner[k] = v;
      }
      // The two triangles must share a diagonal, so that together they cover the parallelogram.
      auto shared = [&]() {
        std::vector<long long> s;
        for (int i = 0; i < 3; ++i)
          for (int j = 3; j < 6; ++j)
            if (idx[i] == idx[j]) s.push_back(idx[i]);
        return s;
      }();
      auto diagonal = [&](long long x, long long y) {
        return (x == corner[0] && y == corner[3]) || (x == corner[3] && y == corner[0]) ||
               (x == corner[1] && y == corner[2]) || (x == corner[2] && y == corner[1]);
      };
      if (corner[0] >= 0 && corner[1] >= 0 && corner[2] >= 0 && corner[3] >= 0 && shared.size() == 2 &&
          diagonal(shared[0], shared[1])) {
        V3 p00 = at(P, corner[0]), p10 = at(P, corner[1]), p01 = at(P, corner[2]), p11 = at(P, corner[3]);
        V3 face = cross(sub(at(P, idx[1]), at(P, idx[0])), sub(at(P, idx[2]), at(P, idx[0])));
        bool flip = c.reverse;
        if (!N.empty()) {
          V3 n0 = at(N, idx[0]);
          flip = dot(n0, face) < 0;
        }
        // The quad's natural side is (p10 − p00) × (p01 − p00); the mesh's is its winding.
        bool quad_agrees = dot(cross(sub(p10, p00), sub(p01, p00)), face) > 0;
        if (auto q = parallelogram(p00, p10, p01, p11, quad_agrees == flip)) {
          a.find("P"), a.find("indices"), a.find("uv"), a.find("N");
          a.note("uv", Status::Translated, "a unit-square parallelogram: a Sweep quad with the same uvs");
          out.push_back(*q);
          return out;
        }
      }
    }
    if (!uv.empty()) a.note(type == "plymesh" ? "filename" : "uv", Status::Approximated, "Sweep meshes carry no uv: textures see uv 0");
    out.push_back(mesh(a, std::move(P), std::move(idx), N, c, type.c_str()));
  } else if (type == "bilinearmesh") {
    std::vector<double> P = a.get_numbers("P");
    std::vector<long long> idx;
    for (double i : a.get_numbers("indices")) idx.push_back((long long)i);
    if (P.empty() || P.size() % 3) a.fail("P", "needs points");
    long long nv = (long long)P.size() / 3;
    if (idx.empty()) {
      if (nv != 4) a.fail("indices", "bilinearmesh without indices needs exactly four points");
      idx = {0, 1, 2, 3};
    }
    if (idx.size() % 4) a.fail("indices", "needs a multiple of 4 indices");
    for (long long i : idx)
      if (i < 0 || i >= nv) a.fail("indices", "index " + std::to_string(i) + " outside the " + std::to_string(nv) + " points");
    if (a.has("uv")) a.note("uv", Status::Approximated, "the patch's own uv (0-1 along its edges) is used");
    if (a.has("N")) a.note("N", Status::Approximated, "shading normals dropped");
    std::vector<long long> tris;
    bool bent = false;
    for (size_t q = 0; q < idx.size(); q += 4) {
      V3 p00 = at(P, idx[q]), p10 = at(P, idx[q + 1]), p01 = at(P, idx[q + 2]), p11 = at(P, idx[q + 3]);
      if (idx.size() == 4) {
        if (auto j = parallelogram(p00, p10, p01, p11, c.reverse)) {
          out.push_back(*j);
          return out;
        }
      }
      bent = true;
      tris.insert(tris.end(), {idx[q], idx[q + 1], idx[q + 3], idx[q], idx[q + 3], idx[q + 2]});
    }
    if (bent) a.directive_status(Status::Approximated, "bilinear patches as two triangles each (exact only for parallelograms)");
    ShapeContext flat{c.reverse, c.tex, c.opts};
    out.push_back(mesh(a, std::move(P), std::move(tris), {}, flat, "bilinearmesh"));
  } else {
    a.directive_status(Status::Ignored, "shape \"" + type + "\" is outside the subset");
  }
  return out;
}

}  // namespace sweep::pbrt
