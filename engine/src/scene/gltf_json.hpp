#pragma once
// Checks on a glTF file's JSON made before tinygltf sees it (internal to the loader).
//
// tinygltf 2.7 recurses once per nesting level when it converts JSON into its Value tree (a
// file nested 20 000 levels deep overflows the stack), and it quietly drops what it cannot use:
// an index of -2 reads as "absent", an extension that is not an object vanishes, a
// baseColorFactor with 5 values loses the whole material. These checks find such files first so
// that the loader can name the problem instead of rendering something else.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace eng::scene::detail {

// The deepest nesting of JSON arrays and objects in `text`, counting no further than
// `limit + 1` (so a hostile text costs one linear scan). Brackets inside strings do not count.
size_t json_depth(std::string_view text, size_t limit);

struct JsonCheck {
    // The first problem that makes the file unusable, as "where: what" (e.g.
    // "meshes[0].primitives[1].indices is -2, not an index (a non-negative integer)").
    std::optional<std::string> error;
    // Indices past the end of their array. The loader reports one as an error where it uses it;
    // elsewhere (a texture no material uses, in files real exporters write) it is a warning.
    std::vector<std::string> dangling;
};

// Checks a parsed glTF document for what tinygltf would hide: every index property is a
// non-negative integer (and is listed in `dangling` when past its array); the fixed-size vectors
// (baseColorFactor, emissiveFactor, translation, rotation, scale, matrix, light colour) have
// their sizes and only numbers; the scalar properties the loader reads are numbers; objects the
// loader descends into are objects; and every number outside `extras` fits in a 32-bit float,
// the precision the engine keeps.
JsonCheck check_gltf_json(const nlohmann::json& root);

}  // namespace eng::scene::detail
