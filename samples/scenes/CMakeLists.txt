# The sample scenes app (the README's main job): renders a built-in scene or a glTF file, headless
# by default where there is no display, and prints per-node GPU timings.
add_executable(lpv_scenes main.cpp)
target_link_libraries(lpv_scenes PRIVATE sample_common glfw)
engine_set_warnings(lpv_scenes)
