// A second opinion on every glTF file the tests load or reject: the Khronos glTF-Validator
// (npm's gltf-validator, run by node; tests/validator/README.md). The files are those the scene
// tests write (they run first: ctest fixture "gltf_files"), the truth kit's and ../shared's.
//
// The two verdicts must agree, or the disagreement must be one documented here:
//  - the validator reports errors and the loader accepts the file: each error's code and JSON
//    pointer must be in kAcceptedErrors, with the reason the loader accepts it (and, where
//    the loader changes something, the warning it must give);
//  - the validator passes and the loader rejects the file: the loader's message must say what
//    the engine does not support ("not supported") or which of its limits the file exceeds
//    ("LoadOptions::").
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/scene/gltf.hpp"
#include "engine/util/error.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

namespace fs = std::filesystem;

struct AcceptedError {
    const char* code;
    const char* pointer;  // a fragment of the issue's JSON pointer
    const char* reason;
    const char* warning;  // what the loader must warn, or nullptr when it changes nothing
};

// Validator errors the loader accepts, and why.
const AcceptedError kAcceptedErrors[] = {
    {"VALUE_NOT_IN_RANGE", "/KHR_lights_punctual/lights/",
     "a light colour above 1 (the spec's range is 0-1): scaled to a peak of 1 with the factor "
     "moved into the irradiance, which is what the author asked for",
     nullptr},
    {"VALUE_NOT_IN_RANGE", "/emissiveFactor/",
     "emissiveFactor above 1 (nvpro's Cornell box has 3): emission is radiance, kept as written",
     nullptr},
    {"UNRESOLVED_REFERENCE", "/source",
     "a texture names an image the file lacks; where a material uses it the load fails, where "
     "none does (nvpro's Cornell box) the file renders as meant",
     "textures["},
    {"IO_ERROR", "/images/",
     "a texture image file is missing: the material keeps its baseColorFactor",
     "could not be read"},
    {"MESH_PRIMITIVE_TOO_FEW_TEXCOORDS", "/meshes/",
     "a textured material on a primitive without TEXCOORD_0: the texture is sampled at (0, 0)",
     "no TEXCOORD_0"},
};

struct Issue {
    std::string code, pointer, message;
};

struct Report {
    std::string failed;  // the validator could not read the file at all
    int errors = 0;
    std::vector<Issue> issues;  // severity 0 (errors) only
};

struct Verdict {
    bool accepted = false;
    std::string message;  // the error, when rejected
    std::vector<std::string> warnings;
};

fs::path validator_dir() {
    return fs::path(VALIDATOR_DIR);
}

bool validator_installed() {
    return std::system("command -v node > /dev/null 2>&1") == 0 &&
           fs::exists(validator_dir() / "node_modules" / "gltf-validator" / "package.json");
}

bool is_gltf(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && (p.extension() == ".gltf" || p.extension() == ".glb");
}

// The files: what the scene tests wrote, the truth kit, ../shared's scenes.
std::vector<fs::path> test_files() {
    std::vector<fs::path> files;
    const auto add_tree = [&](const fs::path& root) {
        std::error_code ec;
        if (!fs::is_directory(root, ec)) return;
        for (auto it = fs::recursive_directory_iterator(root, ec);
             it != fs::recursive_directory_iterator(); it.increment(ec)) {
            if (is_gltf(it->path())) files.push_back(it->path());
        }
    };
    std::error_code ec;
    const fs::path all_output = output_dir().parent_path();  // output_dir() is this suite's
    for (const auto& entry : fs::directory_iterator(all_output, ec)) {
        // gtest's output folders are named after the tests; the scene suites start with Gltf.
        if (entry.path().filename().string().starts_with("Gltf")) add_tree(entry.path());
    }
    add_tree(fs::path(PROJECT_DIR) / "tests" / "truth");
    add_tree(fs::path(PROJECT_DIR) / "tests" / "fuzz" / "regressions");
    add_tree(fs::path(SHARED_DIR) / "scenes");
    std::sort(files.begin(), files.end());
    return files;
}

std::map<fs::path, Report> validate(const std::vector<fs::path>& files) {
    std::string command = "node " + (validator_dir() / "validate.js").string();
    for (const fs::path& f : files) command += " '" + f.string() + "'";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) fail("cannot run {}", command);
    std::string output;
    std::array<char, 65536> buffer{};
    while (std::fgets(buffer.data(), int(buffer.size()), pipe)) output += buffer.data();
    const int status = ::pclose(pipe);
    if (status != 0) fail("the validator exited with status {}:\n{}", status, output);
    std::map<fs::path, Report> reports;
    size_t start = 0;
    while (start < output.size()) {
        size_t end = output.find('\n', start);
        if (end == std::string::npos) end = output.size();
        const nlohmann::json line = nlohmann::json::parse(output.substr(start, end - start));
        Report r;
        if (line.contains("failed")) {
            r.failed = line["failed"].get<std::string>();
        } else {
            r.errors = line["errors"].get<int>();
            for (const auto& i : line["issues"]) {
                if (i["severity"].get<int>() != 0) continue;
                r.issues.push_back({i["code"].get<std::string>(), i["pointer"].get<std::string>(),
                                    i["message"].get<std::string>()});
            }
        }
        reports[fs::path(line["file"].get<std::string>())] = std::move(r);
        start = end + 1;
    }
    return reports;
}

Verdict load(const fs::path& file) {
    Verdict v;
    try {
        const scene::Scene s = scene::load_gltf(file);
        v.accepted = true;
        v.warnings = s.warnings;
    } catch (const Error& e) {
        v.message = e.what();
    }
    return v;
}

const AcceptedError* accepted_error(const Issue& issue) {
    for (const AcceptedError& a : kAcceptedErrors) {
        if (issue.code == a.code && issue.pointer.find(a.pointer) != std::string::npos) return &a;
    }
    return nullptr;
}

TEST(GltfValidator, AgreesWithTheLoaderOnEveryFileTheTestsUse) {
    if (!validator_installed()) {
        const std::string why =
            "the glTF-Validator is not installed (node and tests/validator/node_modules): run "
            "bash .ci/setup";
        if (in_ci()) FAIL() << why;
        GTEST_SKIP() << why;
    }
    const std::vector<fs::path> files = test_files();
    // The scene tests write about 80 files, the kit has 5: a short list means the collection
    // broke, not that everything agrees.
    ASSERT_GE(files.size(), 60u) << "too few glTF files found under " << output_dir().parent_path();
    const std::map<fs::path, Report> reports = validate(files);
    size_t both_accept = 0, both_reject = 0, documented = 0;
    for (const fs::path& file : files) {
        const auto it = reports.find(file);
        ASSERT_NE(it, reports.end()) << "no validator report for " << file;
        const Report& report = it->second;
        const Verdict ours = load(file);
        const bool valid = report.failed.empty() && report.errors == 0;
        const std::string name = fs::relative(file, fs::path(PROJECT_DIR).parent_path()).string();
        if (valid && ours.accepted) {
            ++both_accept;
        } else if (!valid && !ours.accepted) {
            ++both_reject;
        } else if (valid) {
            // We reject what the validator passes: say what is not supported or which limit.
            const bool says = ours.message.find("not supported") != std::string::npos ||
                              ours.message.find("LoadOptions::") != std::string::npos;
            EXPECT_TRUE(says) << name
                              << ": the validator passes it, and the loader's message does not "
                                 "say what is not supported: "
                              << ours.message;
            ++documented;
        } else {
            // We accept what the validator rejects: every error must be a documented one.
            EXPECT_TRUE(report.failed.empty()) << name << ": the validator cannot read it ("
                                               << report.failed << ") but the loader accepts it";
            for (const Issue& issue : report.issues) {
                const AcceptedError* a = accepted_error(issue);
                EXPECT_NE(a, nullptr) << name << ": the loader accepts a file with the validator "
                                      << "error " << issue.code << " at " << issue.pointer << " ("
                                      << issue.message << ")";
                if (!a || !a->warning) continue;
                bool warned = false;
                for (const std::string& w : ours.warnings) {
                    warned = warned || w.find(a->warning) != std::string::npos;
                }
                EXPECT_TRUE(warned) << name << ": " << issue.code << " is accepted only with a "
                                    << "warning containing '" << a->warning << "'";
            }
            ++documented;
        }
    }
    std::printf(
        "%zu files: %zu valid and loaded, %zu invalid and rejected, %zu disagreements, each "
        "documented\n",
        files.size(), both_accept, both_reject, documented);
}

}  // namespace
}  // namespace eng::test
