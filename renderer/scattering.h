// Building blocks shared by the BSDF plugins: mirror and refraction directions, dielectric and
// conductor Fresnel equations, and the GGX / Trowbridge-Reitz microfacet distribution with
// visible-normal sampling (Heitz 2018). All directions are in the local shading frame (z = normal)
// and point away from the surface.
#pragma once
#include <complex>
#include <optional>

#include "renderer/math.h"

namespace sweep {

inline Vec3 reflect_z(Vec3 wo) { return {-wo.x, -wo.y, wo.z}; }
inline Vec3 reflect(Vec3 wo, Vec3 n) { return -wo + n * (2 * dot(wo, n)); }

// Refraction of `wo` through a surface with normal `n` (on wo's side) and relative index
// eta = η_transmitted / η_incident. nullopt on total internal reflection.
inline std::optional<Vec3> refract(Vec3 wo, Vec3 n, float eta) {
  float cos_i = dot(wo, n);
  float sin2_t = std::max(0.f, 1 - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1) return std::nullopt;
  float cos_t = std::sqrt(1 - sin2_t);
  return -wo / eta + n * (cos_i / eta - cos_t);
}

// Unpolarised Fresnel reflectance of a dielectric interface; `cos_i` is the cosine on the incident
// side (negative: arriving from inside), `eta` = η_inside / η_outside.
inline float fresnel_dielectric(float cos_i, float eta) {
  cos_i = std::clamp(cos_i, -1.f, 1.f);
  if (cos_i < 0) {
    eta = 1 / eta;
    cos_i = -cos_i;
  }
  float sin2_t = (1 - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1) return 1.f;
  float cos_t = safe_sqrt(1 - sin2_t);
  float r_par = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  float r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (r_par * r_par + r_perp * r_perp);
}

// Exact unpolarised Fresnel reflectance of a conductor of complex index n + ik (relative to the
// outside medium), cos_i ∈ [0, 1]: the dielectric formulas with a complex refracted cosine.
inline float fresnel_conductor(float cos_i, float n, float k) {
  using C = std::complex<float>;
  cos_i = std::clamp(cos_i, 0.f, 1.f);
  C eta(n, k);
  C sin2_t = C(1 - cos_i * cos_i) / (eta * eta);
  C cos_t = std::sqrt(C(1.f) - sin2_t);
  C r_par = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  C r_perp = (C(cos_i) - eta * cos_t) / (C(cos_i) + eta * cos_t);
  return 0.5f * (std::norm(r_par) + std::norm(r_perp));
}

// GGX / Trowbridge-Reitz distribution of microfacet normals, anisotropic (α along x and y).
struct Ggx {
  float ax = 0.1f, ay = 0.1f;

  // Below this α the lobe is numerically a mirror; callers treat it as a delta.
  bool effectively_smooth() const { return std::max(ax, ay) < 1e-3f; }

  // D(m), normalised so that ∫ D(m) cos θ_m dm = 1.
  float D(Vec3 m) const {
    if (m.z <= 0) return 0;
    float e = sqr(m.x / ax) + sqr(m.y / ay) + sqr(m.z);
    return 1 / (kPi * ax * ay * e * e);
  }
  // Smith Λ(w) for the height-uncorrelated masking function G1 = 1 / (1 + Λ).
  float lambda(Vec3 w) const {
    float z2 = w.z * w.z;
    if (z2 == 0) return std::numeric_limits<float>::infinity();
    float a2_tan2 = (sqr(w.x * ax) + sqr(w.y * ay)) / z2;
    return 0.5f * (std::sqrt(1 + a2_tan2) - 1);
  }
  float G1(Vec3 w) const { return 1 / (1 + lambda(w)); }
  // Height-correlated masking-shadowing.
  float G(Vec3 wo, Vec3 wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }
  // Density of visible normals seen from w (w.z > 0): G1(w) max(0, w·m) D(m) / w.z.
  float D_visible(Vec3 w, Vec3 m) const {
    float c = dot(w, m);
    if (c <= 0 || w.z <= 0) return 0;
    return G1(w) * c * D(m) / w.z;
  }
  // Samples a visible normal for a direction w with w.z > 0 (Heitz 2018, "Sampling the GGX
  // Distribution of Visible Normals"): stretch w to the α = 1 configuration, sample the projected
  // hemisphere of the truncated disc, lift to the hemisphere and unstretch.
  Vec3 sample_visible(Vec3 w, Vec2 u) const {
    Vec3 wh = normalize(Vec3{ax * w.x, ay * w.y, w.z});
    float len2 = wh.x * wh.x + wh.y * wh.y;
    Vec3 t1 = len2 > 0 ? Vec3{-wh.y, wh.x, 0} / std::sqrt(len2) : Vec3{1, 0, 0};
    Vec3 t2 = cross(wh, t1);
    float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
    float p1 = r * std::cos(phi), p2 = r * std::sin(phi);
    float s = 0.5f * (1 + wh.z);
    p2 = (1 - s) * safe_sqrt(1 - p1 * p1) + s * p2;
    Vec3 nh = t1 * p1 + t2 * p2 + wh * safe_sqrt(1 - p1 * p1 - p2 * p2);
    return normalize(Vec3{ax * nh.x, ay * nh.y, std::max(1e-6f, nh.z)});
  }
};

}  // namespace sweep
