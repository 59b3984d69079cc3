# Shared by the sample programs and the image tests: the frame renderer (which modules run in
# which order), layer capture and image output.
add_library(sample_common STATIC
    src/cli.cpp src/gi_options.cpp src/output.cpp src/overlay.cpp src/renderer.cpp src/timing_stats.cpp
    src/ui.cpp)
target_include_directories(sample_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sample_common PUBLIC lpv::engine lpv::assets lpv::direct lpv::gi PkgConfig::imgui
    PRIVATE PkgConfig::stb)
engine_set_warnings(sample_common)
