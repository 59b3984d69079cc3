# lpv_bench: the paper's tables and figures on the current device, derived figures and the
# roofline of the propagation passes. See --help; --quick runs in well under a minute.
add_executable(lpv_bench main.cpp paper.cpp probes.cpp report.cpp figures.cpp)
target_link_libraries(lpv_bench PRIVATE sample_common nlohmann_json::nlohmann_json PkgConfig::stb)
include(${PROJECT_SOURCE_DIR}/shaders/bench/shaders.cmake)
engine_embed_shaders(lpv_bench NAMESPACE bench)
engine_set_warnings(lpv_bench)
