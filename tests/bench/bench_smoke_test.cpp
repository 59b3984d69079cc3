// The benchmark's --quick mode runs and writes every output, and each output parses. Its
// numbers are not checked: speed is measured by the benchmark, never asserted by tests.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/image/image.hpp"
#include "engine/image/image_files.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(Bench, QuickModeWritesTablesFiguresAndPlotsThatParse) {
    const auto out = output_dir() / "quick";
    std::filesystem::remove_all(out);
    const std::string cmd =
        std::string(LPV_BENCH_EXE) + " --quick --validation --out " + out.string() + " 2>&1";
    std::FILE* pipe = ::popen(cmd.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[1024];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    const int status = ::pclose(pipe);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
    for (const char* heading : {"Table 1", "Table 2", "Table 3", "Derived", "Roofline",
                                "only when needed", "Extensions"}) {
        EXPECT_NE(output.find(heading), std::string::npos) << heading << " not printed";
    }

    const auto results = nlohmann::json::parse(slurp(out / "results.json"));
    EXPECT_FALSE(results["device"]["name"].get<std::string>().empty());
    EXPECT_EQ(results["table1"].size(), 2u);
    EXPECT_EQ(results["table2"].size(), 2u);
    EXPECT_EQ(results["table3"].size(), 2u);
    for (const char* v :
         {"compute-gather", "compute-scatter", "graphics-gather", "graphics-scatter"}) {
        EXPECT_TRUE(results["table2"][0].contains(v)) << v;
        EXPECT_TRUE(results["roofline"]["variants"].contains(v)) << v;
        EXPECT_TRUE(results["derived"].contains(v)) << v;
    }
    // The probe asked for 256 MiB and got what the device allows a storage binding.
    EXPECT_GT(results["roofline"]["probe_bytes"].get<double>(), 0.0);
    EXPECT_LE(results["roofline"]["probe_bytes"].get<double>(), double(256u << 20));
    for (const char* key : {"rebuilt_ms", "camera_only_ms", "walking_rebuilt_ms", "walking_ms",
                            "walking_cascades_built_per_frame"}) {
        EXPECT_TRUE(results["reuse"].contains(key)) << key;
    }
    for (const char* x : {"sky_light", "fog", "glossy", "bounces"}) {
        EXPECT_GT(results["extensions"][x]["own_nodes_ms"].get<double>(), 0.0) << x;
    }
    EXPECT_GT(results["extensions"]["translucency"]["gi_on_ms"].get<double>(), 0.0);
    for (const char* file : {"table1.json", "table2.json", "table3.json"}) {
        EXPECT_NO_THROW(nlohmann::json::parse(slurp(out / file))) << file;
    }
    for (const char* file :
         {"table1.csv", "table2.csv", "table3.csv", "derived.csv", "roofline.csv"}) {
        const std::string csv = slurp(out / file);
        ASSERT_FALSE(csv.empty()) << file;
        const size_t lines = size_t(std::count(csv.begin(), csv.end(), '\n'));
        const size_t header_cols =
            size_t(std::count(csv.begin(), csv.begin() + csv.find('\n'), ',')) + 1;
        EXPECT_GE(lines, 3u) << file;
        EXPECT_GE(header_cols, 2u) << file;
    }
    for (const char* png :
         {"table1.png", "table2.png", "table3.png", "figure3.png", "figure4.png"}) {
        const img::Image image = img::read_png(out / png);
        EXPECT_GT(image.width, 100u) << png;
    }
    EXPECT_FALSE(slurp(out / "tables.md").empty());
}

}  // namespace
}  // namespace eng::test
