#pragma once
// glTF 2.0 loader (.gltf with external or embedded buffers, and .glb), built on tinygltf.
//
// What it reads from the default scene (scene 0 when the file names none; every root node when
// the file has no scenes):
//  - TRIANGLES primitives, indexed or not (indices are generated); TRIANGLE_STRIP and
//    TRIANGLE_FAN are converted to triangle lists. POSITION (float VEC3), NORMAL (float VEC3;
//    smooth area-weighted normals are computed when absent), TEXCOORD_0 (float, or normalised
//    unsigned byte/short VEC2). Node transforms (TRS or matrix) are baked into world-space
//    vertices; normals use the inverse-transpose and the winding is flipped under mirroring.
//  - Materials: baseColorFactor, baseColorTexture (decoded to RGBA8 sRGB), metallic, roughness,
//    emissiveFactor (times KHR_materials_emissive_strength, and its emissiveTexture, decoded as
//    the base colour's), KHR_materials_diffuse_transmission's factors (its textures are
//    reported and skipped). Primitives without a material get a white default material
//    appended after the file's own.
//  - KHR_lights_punctual directional lights (direction = the node's -Z in world space,
//    irradiance = intensity in lux / 683) and perspective cameras.
//
// Not supported, reported in Scene::warnings and skipped: point and spot lights, orthographic
// cameras, POINTS/LINES primitives, a texture image that is missing or cannot be decoded (the
// material keeps its factor), a texCoord other than 0 (TEXCOORD_0 is used), alphaMode MASK and
// BLEND (drawn opaque).
// tinygltf's own warnings are passed on prefixed "tinygltf: ". Sparse and bufferView-less
// accessors are rejected as errors. Degenerate triangles of strips and fans are dropped. A light
// colour above 1 is scaled to a peak of 1 with the factor moved into the irradiance; a camera
// without zfar (infinite) gets max(100, 1e5 * znear).
//
// Everything else that makes a file unusable throws eng::Error whose message starts with the
// file's path and names the problem and the object (accessor, mesh and primitive, node, ...):
// a missing or unreadable file, invalid JSON, a truncated .bin or .glb, an accessor outside its
// buffer view or buffer, a wrong accessor type, an index past the vertex count, a NaN or
// infinite position, a node cycle, a required extension other than KHR_lights_punctual. Every
// accessor is checked before it is read, so no input makes the loader read out of bounds.
// Before tinygltf parses the JSON, what tinygltf would silently drop is an error too: an index
// that is negative, not an integer or past its array; a vector of the wrong size (a 5-value
// baseColorFactor); an extension or object of the wrong JSON type; a number that does not fit
// in a float (gltf_json.hpp). A scene that keeps no triangles is an error naming what was
// skipped.
//
// Hostile files cost bounded time and memory (LoadOptions): JSON nesting is limited before
// parsing; only regular files are read (no directories, devices or FIFOs), each one's size
// checked against the budget before it is read; image dimensions are checked before decoding;
// URIs may not leave the asset's folder. Float results are checked after conversion, so a
// translation of 1e300 or an intensity of 1e300 is an error, not an infinite vertex or light.
//
// Scene::name is the file's stem, Scene::node_count the number of nodes in the loaded scene,
// Scene::meshes has one entry per glTF mesh (Draw::mesh is the glTF mesh index), and there is
// one Draw per primitive per node that instances it.
#include <cstdint>
#include <filesystem>
#include <span>

#include "engine/scene/scene.hpp"

namespace eng::scene {

struct LoadOptions {
    // Bytes one load may read in all: the file and every buffer and image file it names.
    uint64_t max_bytes = uint64_t(2) << 30;
    // Pixels of one decoded image (4 bytes each), checked from its header before decoding.
    uint64_t max_image_pixels = uint64_t(8192) * 8192;
    // Nesting of JSON arrays and objects (real files nest about 8 deep).
    uint32_t max_json_depth = 64;
    // The largest |coordinate| of a vertex after its node transforms, metres: a float keeps 1 m
    // steps at 1e7, and the shadow and GI fits square distances.
    float max_coordinate = 1.0e7f;
    // When false (the default) a URI may name only a file inside the glTF's folder, after
    // resolving "..", symlinks and percent-encoding; a file that names /etc/passwd is an error.
    bool allow_external_uris = false;
};

Scene load_gltf(const std::filesystem::path& path, const LoadOptions& options = {});

// The same for a file already in memory (from an archive, a network, a fuzzer): `contents` are
// the .gltf or .glb bytes; `path` names it in messages and is where its URIs resolve (its
// folder) and whether it is binary (a .glb extension, or the GLB magic). Nothing is read for
// the file itself.
Scene load_gltf(std::span<const uint8_t> contents, const std::filesystem::path& path,
                const LoadOptions& options = {});

}  // namespace eng::scene
