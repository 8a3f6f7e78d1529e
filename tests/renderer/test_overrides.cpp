// --set PATH=VALUE: assignment by JSON path (creating intermediate objects), array elements by
// index, bare words as strings, and PATH=null removal; bad paths are one-line input errors.
#include <catch2/catch.hpp>

#include "renderer/scene.h"

using namespace sweep;

TEST_CASE("scene overrides assign, create, index and remove values by path", "[overrides]") {
  json j = {{"camera", {{"fov", 40}, {"focus_distance", 2}}}, {"objects", {{{"name", "a"}}, {{"name", "b"}}}}};
  apply_override(j, "camera.fov=30");
  CHECK(j["camera"]["fov"] == 30);
  apply_override(j, "camera.bokeh.type=bowl");  // creates camera.bokeh, a bare word is a string
  CHECK(j["camera"]["bokeh"]["type"] == "bowl");
  apply_override(j, "objects[1].velocity=[1,0,0]");
  CHECK(j["objects"][1]["velocity"] == json({1, 0, 0}));
  apply_override(j, "objects.0.name=fish");
  CHECK(j["objects"][0]["name"] == "fish");
  apply_override(j, "camera.focus_distance=null");
  CHECK(!j["camera"].contains("focus_distance"));
  CHECK_THROWS_AS(apply_override(j, "camera.focus_distance=null"), InputError);  // nothing left to remove
  CHECK_THROWS_AS(apply_override(j, "objects[5].name=x"), InputError);
  CHECK_THROWS_AS(apply_override(j, "camera.fov.x=1"), InputError);  // fov is a number, not an object
  CHECK_THROWS_AS(apply_override(j, "novalue"), InputError);
}
