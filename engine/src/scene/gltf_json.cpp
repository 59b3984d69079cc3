#include "gltf_json.hpp"

#include <array>
#include <cfloat>
#include <cmath>
#include <initializer_list>
#include <span>

#include <fmt/format.h>

namespace eng::scene::detail {

using nlohmann::json;

size_t json_depth(std::string_view text, size_t limit) {
    size_t depth = 0, deepest = 0;
    bool in_string = false, escaped = false;
    for (const char c : text) {
        if (in_string) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                in_string = false;
            continue;
        }
        switch (c) {
            case '"':
                in_string = true;
                break;
            case '[':
            case '{':
                deepest = std::max(deepest, ++depth);
                if (deepest > limit) return deepest;
                break;
            case ']':
            case '}':
                if (depth > 0) --depth;  // unbalanced text is the JSON parser's to report
                break;
            default:
                break;
        }
    }
    return deepest;
}

namespace {

// A property pattern: object keys, with "*" for every element of an array or member of an
// object ("meshes/*/primitives/*/attributes/*").
using Pattern = std::initializer_list<std::string_view>;

// "a number", "an object", ... for messages.
std::string a_type(const json& v) {
    const std::string_view type = v.type_name();
    return fmt::format("{} {}", type == "object" || type == "array" ? "an" : "a", type);
}

// A value as the file wrote it, shortened: a hostile array may hold millions of elements.
std::string shown(const json& v) {
    std::string text = v.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
}

std::string member(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
}

// Calls `visit(value, path)` for every value `pattern` reaches, stopping at the first problem
// (returned). A value on the way that has the wrong kind (an object expected, a number found)
// is a problem of its own.
template <typename Visit>
std::optional<std::string> walk(const json& node, const std::string_view* step,
                                const std::string_view* end, const std::string& path,
                                Visit&& visit) {
    if (step == end) return visit(node, path);
    if (*step == "*") {
        if (node.is_array()) {
            for (size_t i = 0; i < node.size(); ++i) {
                if (auto p = walk(node[i], step + 1, end, fmt::format("{}[{}]", path, i), visit))
                    return p;
            }
            return std::nullopt;
        }
        if (node.is_object()) {
            for (const auto& [key, value] : node.items()) {
                if (auto p = walk(value, step + 1, end, member(path, key), visit)) return p;
            }
            return std::nullopt;
        }
        return fmt::format("{} is {}, expected an array or an object", path, a_type(node));
    }
    if (!node.is_object()) {
        return fmt::format("{} is {}, expected an object", path.empty() ? "the file" : path,
                           a_type(node));
    }
    const auto it = node.find(*step);
    if (it == node.end()) return std::nullopt;
    return walk(*it, step + 1, end, member(path, *step), visit);
}

template <typename Visit>
std::optional<std::string> each(const json& root, Pattern pattern, Visit&& visit) {
    return walk(root, pattern.begin(), pattern.end(), "", visit);
}

// Index properties and the array each one indexes.
struct IndexRule {
    Pattern property;
    Pattern target;
    const char* target_name;
};

const std::array<IndexRule, 30>& index_rules() {
    static const std::array<IndexRule, 30> rules{{
        {{"scene"}, {"scenes"}, "scenes"},
        {{"scenes", "*", "nodes", "*"}, {"nodes"}, "nodes"},
        {{"nodes", "*", "mesh"}, {"meshes"}, "meshes"},
        {{"nodes", "*", "camera"}, {"cameras"}, "cameras"},
        {{"nodes", "*", "skin"}, {"skins"}, "skins"},
        {{"nodes", "*", "children", "*"}, {"nodes"}, "nodes"},
        {{"nodes", "*", "extensions", "KHR_lights_punctual", "light"},
         {"extensions", "KHR_lights_punctual", "lights"},
         "KHR_lights_punctual lights"},
        {{"meshes", "*", "primitives", "*", "indices"}, {"accessors"}, "accessors"},
        {{"meshes", "*", "primitives", "*", "material"}, {"materials"}, "materials"},
        {{"meshes", "*", "primitives", "*", "attributes", "*"}, {"accessors"}, "accessors"},
        {{"meshes", "*", "primitives", "*", "targets", "*", "*"}, {"accessors"}, "accessors"},
        {{"accessors", "*", "bufferView"}, {"bufferViews"}, "buffer views"},
        {{"accessors", "*", "sparse", "indices", "bufferView"}, {"bufferViews"}, "buffer views"},
        {{"accessors", "*", "sparse", "values", "bufferView"}, {"bufferViews"}, "buffer views"},
        {{"bufferViews", "*", "buffer"}, {"buffers"}, "buffers"},
        {{"materials", "*", "pbrMetallicRoughness", "baseColorTexture", "index"},
         {"textures"},
         "textures"},
        {{"materials", "*", "pbrMetallicRoughness", "metallicRoughnessTexture", "index"},
         {"textures"},
         "textures"},
        {{"materials", "*", "normalTexture", "index"}, {"textures"}, "textures"},
        {{"materials", "*", "occlusionTexture", "index"}, {"textures"}, "textures"},
        {{"materials", "*", "emissiveTexture", "index"}, {"textures"}, "textures"},
        {{"textures", "*", "source"}, {"images"}, "images"},
        {{"textures", "*", "sampler"}, {"samplers"}, "samplers"},
        {{"images", "*", "bufferView"}, {"bufferViews"}, "buffer views"},
        {{"skins", "*", "inverseBindMatrices"}, {"accessors"}, "accessors"},
        {{"skins", "*", "skeleton"}, {"nodes"}, "nodes"},
        {{"skins", "*", "joints", "*"}, {"nodes"}, "nodes"},
        {{"animations", "*", "channels", "*", "target", "node"}, {"nodes"}, "nodes"},
        {{"animations", "*", "samplers", "*", "input"}, {"accessors"}, "accessors"},
        {{"animations", "*", "samplers", "*", "output"}, {"accessors"}, "accessors"},
        // A channel's sampler indexes its own animation's samplers: checked as an integer only.
        {{"animations", "*", "channels", "*", "sampler"}, {}, nullptr},
    }};
    return rules;
}

struct VectorRule {
    Pattern property;
    size_t size;
};

const std::array<VectorRule, 8>& vector_rules() {
    static const std::array<VectorRule, 8> rules{{
        {{"materials", "*", "pbrMetallicRoughness", "baseColorFactor"}, 4},
        {{"materials", "*", "emissiveFactor"}, 3},
        {{"nodes", "*", "translation"}, 3},
        {{"nodes", "*", "rotation"}, 4},
        {{"nodes", "*", "scale"}, 3},
        {{"nodes", "*", "matrix"}, 16},
        {{"extensions", "KHR_lights_punctual", "lights", "*", "color"}, 3},
        {{"materials", "*", "extensions", "KHR_materials_diffuse_transmission",
          "diffuseTransmissionColorFactor"},
         3},
    }};
    return rules;
}

// Scalars the loader reads: a wrong type would silently become the default.
const std::array<Pattern, 13>& number_rules() {
    static const std::array<Pattern, 13> rules{{
        {"materials", "*", "pbrMetallicRoughness", "metallicFactor"},
        {"materials", "*", "pbrMetallicRoughness", "roughnessFactor"},
        {"materials", "*", "alphaCutoff"},
        {"materials", "*", "extensions", "KHR_materials_emissive_strength", "emissiveStrength"},
        {"materials", "*", "extensions", "KHR_materials_diffuse_transmission",
         "diffuseTransmissionFactor"},
        {"materials", "*", "pbrMetallicRoughness", "baseColorTexture", "texCoord"},
        {"materials", "*", "emissiveTexture", "texCoord"},
        {"cameras", "*", "perspective", "yfov"},
        {"cameras", "*", "perspective", "znear"},
        {"cameras", "*", "perspective", "zfar"},
        {"cameras", "*", "perspective", "aspectRatio"},
        {"extensions", "KHR_lights_punctual", "lights", "*", "intensity"},
        {"extensions", "KHR_lights_punctual", "lights", "*", "range"},
    }};
    return rules;
}

// Strings the loader reads (tinygltf reads another type as the default, "OPAQUE").
const std::array<Pattern, 1>& string_rules() {
    static const std::array<Pattern, 1> rules{{
        {"materials", "*", "alphaMode"},
    }};
    return rules;
}

size_t array_size(const json& root, Pattern pattern) {
    const json* node = &root;
    for (std::string_view key : pattern) {
        if (!node->is_object()) return 0;
        const auto it = node->find(key);
        if (it == node->end()) return 0;
        node = &*it;
    }
    return node->is_array() ? node->size() : 0;
}

// Whether `v` is a non-negative integer; a problem if not, and `dangling` if past `count`.
std::optional<std::string> check_index(const json& v, const std::string& path, size_t count,
                                       const char* target, std::vector<std::string>& dangling) {
    const bool index = v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
    if (!index) {
        return fmt::format("{} is {}, not an index (a non-negative integer)", path, shown(v));
    }
    const auto i = v.get<uint64_t>();
    if (target && i >= count) {
        dangling.push_back(fmt::format("{} is {}, but the file has {} {}", path, i, count, target));
    }
    return std::nullopt;
}

// Every number outside `extras` (free-form application data) must fit in a float.
std::optional<std::string> check_numbers(const json& v, const std::string& path) {
    if (v.is_number_float()) {
        const double d = v.get<double>();
        if (!std::isfinite(d) || std::abs(d) > double(FLT_MAX)) {
            return fmt::format(
                "{} is {}, which does not fit in a 32-bit float: numbers beyond a float's range "
                "are not supported (the engine keeps glTF numbers as floats)",
                path, d);
        }
        return std::nullopt;
    }
    if (v.is_array()) {
        for (size_t i = 0; i < v.size(); ++i) {
            if (auto p = check_numbers(v[i], fmt::format("{}[{}]", path, i))) return p;
        }
    } else if (v.is_object()) {
        for (const auto& [key, value] : v.items()) {
            if (key == "extras") continue;
            if (auto p = check_numbers(value, member(path, key))) return p;
        }
    }
    return std::nullopt;
}

std::optional<std::string> first_problem(const json& root, std::vector<std::string>& dangling) {
    if (!root.is_object()) {
        return fmt::format("invalid glTF: the file's JSON is {}, expected an object", a_type(root));
    }
    for (const IndexRule& rule : index_rules()) {
        const size_t count = rule.target_name ? array_size(root, rule.target) : 0;
        auto p = each(root, rule.property, [&](const json& v, const std::string& path) {
            return check_index(v, path, count, rule.target_name, dangling);
        });
        if (p) return p;
    }
    for (const VectorRule& rule : vector_rules()) {
        auto p = each(root, rule.property,
                      [&](const json& v, const std::string& path) -> std::optional<std::string> {
                          if (!v.is_array() || v.size() != rule.size) {
                              return fmt::format("{} is {}, expected an array of {} numbers", path,
                                                 shown(v), rule.size);
                          }
                          for (size_t i = 0; i < v.size(); ++i) {
                              if (!v[i].is_number()) {
                                  return fmt::format("{}[{}] is {}, expected a number", path, i,
                                                     shown(v[i]));
                              }
                          }
                          return std::nullopt;
                      });
        if (p) return p;
    }
    // Scalars of one JSON type: numbers, then strings.
    const auto typed = [&](std::span<const Pattern> rules, bool (json::*is)() const noexcept,
                           const char* expected) -> std::optional<std::string> {
        for (const Pattern& rule : rules) {
            auto p =
                each(root, rule,
                     [&](const json& v, const std::string& path) -> std::optional<std::string> {
                         if ((v.*is)()) return std::nullopt;
                         return fmt::format("{} is {}, expected {}", path, shown(v), expected);
                     });
            if (p) return p;
        }
        return std::nullopt;
    };
    if (auto p = typed(number_rules(), &json::is_number, "a number")) return p;
    if (auto p = typed(string_rules(), &json::is_string, "a string")) return p;
    return check_numbers(root, "");
}

}  // namespace

JsonCheck check_gltf_json(const json& root) {
    JsonCheck check;
    check.error = first_problem(root, check.dangling);
    return check;
}

}  // namespace eng::scene::detail
