#pragma once
// Scenes built in code, so samples and tests need no asset files.
//
// cornell: the Cornell box from the published Cornell measurements (mm), converted as the shared
//   blender-cornell-sun scene is (X = (278 - x) / 1000, Y = y / 1000, Z = -z / 1000): white
//   floor, ceiling and back wall, red left and green right walls, the short and tall blocks, an
//   open front, a 250 mm square hole in the ceiling centred where the published light was, and an
//   albedo-0 exterior shell 5 mm outside the walls and ceiling (so the sun lighting the outside
//   adds nothing). One sun at 70 degrees elevation travelling (-0.3368, -0.9397, 0.0594) with
//   irradiance pi W/m^2; the Blender scene's camera. Meshes, draws, materials, vertices and
//   triangles match cornell.gltf except that the shell's normals point away from the box.
//
// atrium (the default): a Sponza-like courtyard, 30 m along X by 14 m along Z and 13 m high, open
//   to the sky, with two storeys of arcades and enclosed galleries along both long sides, red,
//   green and blue curtains hanging from the upper galleries, and a sun at 60 degrees elevation
//   travelling mostly along +Z, so the north arcade (+Z) is sunlit and the south one in shadow.
//   Layout, sun and camera are described in builtin.cpp.
//
// Both: metres, Y up, unit normals, counter-clockwise front faces, normals outward from solids.
// node_count is the number of meshes plus lights plus cameras (what a glTF export would hold).
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene/scene.hpp"

namespace eng::scene {

Scene cornell_box();
Scene atrium();

// {"atrium", "cornell"}; the first is the default.
std::vector<std::string> builtin_scene_names();
// Throws eng::Error listing the names when `name` is not one of them.
Scene make_builtin_scene(std::string_view name);

}  // namespace eng::scene
