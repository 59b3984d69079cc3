#pragma once
// A GLFW window for windowed mode (the sample app's interactive mode). No GLFW types leak out of
// this header; key and button codes are GLFW's (GLFW_KEY_W, GLFW_MOUSE_BUTTON_RIGHT, ...).
#include <vulkan/vulkan.h>

#include <glm/glm.hpp>
#include <string>
#include <vector>

struct GLFWwindow;

namespace eng::platform {

struct WindowDesc {
    std::string title = "lpv";
    uint32_t width = 1280;
    uint32_t height = 720;
    bool resizable = true;
};

class Window {
public:
    explicit Window(const WindowDesc& desc);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    // Whether a window can be opened here (a display server is reachable).
    static bool display_available();
    // Instance extensions the surface needs.
    static std::vector<std::string> required_instance_extensions();

    VkSurfaceKHR create_surface(VkInstance instance) const;
    bool should_close() const;
    void request_close();
    void poll_events();
    void set_title(const std::string& title);
    void set_size(uint32_t width, uint32_t height);
    VkExtent2D framebuffer_size() const;
    // True once after the framebuffer changed size.
    bool take_resized();
    bool minimized() const;

    bool key_down(int key) const;
    // True once per press.
    bool key_pressed(int key);
    bool mouse_down(int button) const;
    // Cursor movement since the last call, in pixels.
    glm::vec2 take_cursor_delta();
    // The GLFW window, for a UI library's input backend (Dear ImGui's in the sample app).
    GLFWwindow* glfw_window() const;

private:
    struct Impl;
    Impl* impl_;
};

}  // namespace eng::platform
