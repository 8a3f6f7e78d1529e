// Integrator "path": unidirectional path tracing with next-event estimation and multiple
// importance sampling (power heuristic) between light and BSDF sampling, Russian roulette and a
// maximum depth.
//   {"type": "path", "max_depth": 5, "rr_depth": 3, "aovs": []}
// "aovs" lists AOV groups (Z, N, albedo, objectId, motion; integrators/aov_writer.h) written from
// the camera ray's first hit beside the beauty pass.
// max_depth counts scattering events: max_depth 1 gives direct lighting only (pbrt-v4's convention).
// Russian roulette starts after rr_depth bounces, survival probability min(1, max throughput).
// A cut-out's hole (a pass-through event) is not a bounce: the ray goes on unchanged and MIS keeps
// the last scattering vertex; shadow rays cross cut-outs weighted by their pass-through fraction.
#include "integrators/aov_writer.h"
#include "renderer/base/integrator.h"
#include "renderer/scene.h"

namespace sweep {
namespace {

// A path or a shadow ray crosses at most this many cut-out surfaces (a guard against a stack of
// coincident sheets, not a limit any real scene meets).
constexpr int kMaxPassThroughs = 64;

// Fraction of light reaching tmax along a shadow ray: 0 or 1 for opaque blockers, and through
// cut-outs the product of their pass-through fractions (one intersection per surface crossed).
float shadow_transmittance(const Scene& scene, Vec3 o, Vec3 d, float tmax, float time, const SampledWavelengths& w,
                           TraceStats& stats) {
  ++stats.shadow_rays;
  if (!scene.any_pass_through) return scene.accel.occluded(o, d, tmax, time) ? 0.f : 1.f;
  float T = 1;
  for (int crossing = 0; crossing <= kMaxPassThroughs; ++crossing) {
    if (crossing > 0) ++stats.shadow_rays;
    SurfaceHit h;
    if (!scene.accel.intersect(Ray{o, d, tmax, time}, h)) return T;
    const SceneObject& obj = scene.object(h.object);
    T *= obj.material ? obj.material->pass_through(TextureContext{h.p, h.uv}, w) : 0.f;
    if (T == 0) return 0;
    Vec3 beyond = offset_ray_origin(h.p, h.ng, d);
    tmax -= dot(beyond - o, d);
    o = beyond;
  }
  return 0;
}

class PathIntegrator final : public Integrator {
 public:
  PathIntegrator(int max_depth, int rr_depth, Params& p) : max_depth_(max_depth), rr_depth_(rr_depth), aovs_(p, "aovs") {}

  SampledSpectrum Li(const Scene& scene, const Ray& camera_ray, SampledWavelengths& w, Sampler& sampler,
                     TraceStats& stats, std::span<float> aov) const override {
    SampledSpectrum L(0.f), beta(1.f);
    float eta_scale = 1;   // product of η² over refractions: Russian roulette ignores the 1/η² of radiance
    Ray ray = camera_ray;
    bool specular = true;  // the previous vertex was the camera or a delta lobe: no MIS
    float prev_pdf = 0;
    Vec3 prev_p = ray.o;
    const float time = ray.time;
    int bounces = 0, pass_throughs = 0;  // scattering vertices so far; cut-out holes crossed
    // Through a cut-out's hole: the ray goes straight on from just beyond the surface, and the MIS
    // state (specular, prev_pdf, prev_p) stays that of the last scattering vertex. False once a
    // path has crossed too many.
    auto pass_on = [&](const SurfaceHit& h) {
      ray = Ray{offset_ray_origin(h.p, h.ng, ray.d), ray.d, std::numeric_limits<float>::infinity(), time};
      return ++pass_throughs <= kMaxPassThroughs;
    };
    for (int depth = 0;; ++depth) {
      SurfaceHit hit;
      ++stats.rays;
      const bool found = scene.accel.intersect(ray, hit);
      if (depth == 0 && !aovs_.empty()) aovs_.write(scene, ray, found ? &hit : nullptr, w, aov);
      if (!found) {
        for (int li : scene.environment_lights) {
          const Light* env = scene.lights[li].get();
          SampledSpectrum Le = env->environment(ray.d, w);
          if (specular) {
            L += beta * Le;
          } else {
            float lp = scene.light_pmf(li) * env->pdf_environment(ray.d);
            L += beta * Le * power_heuristic(prev_pdf, lp);
          }
        }
        break;
      }
      const SceneObject& obj = scene.object(hit.object);
      if (obj.light >= 0) {
        const Light* light = scene.lights[obj.light].get();
        SampledSpectrum Le = light->emitted(hit, ray.d, w);
        if (!Le.is_black()) {
          if (specular) {
            L += beta * Le;
          } else {
            float lp = scene.light_pmf(obj.light) * light->pdf_hit(prev_p, hit, time);
            L += beta * Le * power_heuristic(prev_pdf, lp);
          }
        }
      }
      if (!obj.material) break;
      TextureContext tc{hit.p, hit.uv};
      const Material& mat = *obj.material;
      if (obj.traits.unlit) {  // its own radiance only: found by this path, never light-sampled, so no MIS
        L += beta * mat.unlit_radiance(tc, w);
        break;
      }
      if (bounces == max_depth_) {
        // No scattering left, but a cut-out's holes still pass the ray on (the last vertex's shadow
        // ray crossed them, and MIS counts on this path for the rest of the light behind them).
        float pass = obj.traits.may_pass_through ? mat.pass_through(tc, w) : 0.f;
        if (pass == 0 || !pass_on(hit)) break;
        beta *= pass;
        continue;
      }

      // Shading frame on the side the ray arrives from.
      Vec3 wo_world = -ray.d;
      Frame frame(hit.ns);
      Vec3 wo = frame.to_local(wo_world);
      if (wo.z == 0) break;

      // Next-event estimation.
      if (!obj.traits.delta && scene.sampled_lights > 0) {
        // A light choice takes its own dimension only when there is a choice: remapping the light
        // sample's coordinate instead would spend its bits on the choice (and a mesh light spends
        // more on its triangle).
        float pmf = 1;
        int li = scene.lights.size() > 1 ? scene.light_choice.sample_discrete(sampler.get_1d(), &pmf) : 0;
        Vec2 ul = sampler.get_2d();
        const Light& light = *scene.lights[li];
        if (auto ls = light.sample(hit.p, time, ul, w)) {
          Vec3 wi = frame.to_local(ls->wi);
          SampledSpectrum f = mat.eval(tc, wo, wi, w);
          // Shading normals must not let light leak through the geometric surface: the light's
          // direction must be a reflection (or a transmission) by both normals alike.
          bool geometric_reflection = dot(ls->wi, hit.ng) * dot(wo_world, hit.ng) > 0;
          if (!f.is_black() && geometric_reflection == (wi.z * wo.z > 0)) {
            Vec3 o = offset_ray_origin(hit.p, hit.ng, ls->wi);
            float tmax = std::isinf(ls->dist) ? std::numeric_limits<float>::infinity() : ls->dist * (1 - 1e-3f);
            if (float T = shadow_transmittance(scene, o, ls->wi, tmax, time, w, stats); T > 0) {
              float light_pdf = pmf * ls->pdf;
              float mis = power_heuristic(light_pdf, mat.pdf(tc, wo, wi, w));
              L += beta * f * ls->L * (T * std::abs(wi.z) * mis / light_pdf);
            }
          }
        }
      } else {
        sampler.skip(scene.lights.size() > 1 ? 3 : 2);  // keep the dimension layout the same on every vertex
      }

      // Continue the path by BSDF sampling.
      float uc = 0.5f;
      if (obj.traits.lobe_choice)
        uc = sampler.get_1d();
      else
        sampler.skip(1);
      Vec2 ub = sampler.get_2d();
      auto bs = mat.sample(tc, wo, uc, ub, w);
      if (!bs || bs->pdf == 0 || bs->f.is_black()) break;
      if (bs->pass_through) {  // the last vertex's shadow ray already crossed this hole
        if (!pass_on(hit)) break;
        beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
        continue;
      }
      ++bounces;
      Vec3 wi_world = frame.to_world(bs->wi);
      if (dot(wi_world, hit.ng) * dot(wo_world, hit.ng) <= 0 && !bs->delta) {
        // Reflection by the shading normal into the geometric surface: no valid path.
        if (bs->wi.z * wo.z > 0) break;
      }
      beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
      eta_scale *= bs->eta * bs->eta;
      specular = bs->delta;
      prev_pdf = bs->pdf;
      prev_p = hit.p;
      ray = Ray{offset_ray_origin(hit.p, hit.ng, wi_world), wi_world, std::numeric_limits<float>::infinity(), time};

      if (bounces >= rr_depth_) {
        float q = std::min(1.f, beta.max() * eta_scale);
        if (sampler.get_1d() >= q) break;
        beta *= 1 / q;
      }
    }
    return L;
  }

  std::vector<std::string> aov_channels() const override { return aovs_.channels(); }
  json describe() const override {
    json j = {{"type", "path"}, {"max_depth", max_depth_}, {"rr_depth", rr_depth_}};
    if (!aovs_.empty()) j["aovs"] = aovs_.groups();
    return j;
  }

 private:
  int max_depth_, rr_depth_;
  AovWriter aovs_;
};

IntegratorRegistry::Registration reg("path", [](Params& p) -> std::unique_ptr<Integrator> {
  int max_depth = p.get_int("max_depth", 5, Range::at_least(0));
  int rr_depth = p.get_int("rr_depth", 3, Range::at_least(1));
  return std::make_unique<PathIntegrator>(max_depth, rr_depth, p);
});

}  // namespace
}  // namespace sweep
