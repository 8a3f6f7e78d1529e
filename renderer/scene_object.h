// One object of a scene: geometry, material, emission, motion and the labels a dataset needs.
#pragma once
#include <string>

#include "renderer/base/material.h"
#include "renderer/motion.h"
#include "renderer/shape.h"

namespace sweep {

struct SceneObject {
  std::string name;
  int index = 0;
  json labels = json::object();  // free-form per-object labels from the scene file
  // Static objects are baked into world space (`instanced` false, motion identity); moving ones,
  // and static ones whose transform a shape cannot absorb, keep object-space geometry and are
  // Embree instances with one transform per time step.
  ShapePtr shape;
  bool instanced = false;
  Motion motion;
  MaterialPtr material;  // null: the object only emits (black surface)
  // The material's constant properties, asked once at load: a path asks them at every vertex,
  // and a virtual call there costs more than the load of a flag.
  struct MaterialTraits {
    bool unlit = false, delta = false, lobe_choice = true, may_pass_through = false;
  } traits;
  SpectrumPtr emission;  // emitted radiance, null if none
  bool two_sided_emission = false;
  int light = -1;        // index into Scene::lights if emissive
  // Object-space reference point (bounding-sphere centre) for depth/velocity labels.
  Vec3 reference_point() const { return shape->bounding_sphere().first; }
  Vec3 world_point(Vec3 p_object, float time01) const { return instanced ? motion.at(time01).point(p_object) : p_object; }
};

}  // namespace sweep
