#include "engine/platform/window.hpp"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <map>

#include "engine/util/error.hpp"
#include "engine/vk/check.hpp"

namespace eng::platform {
namespace {

int& glfw_users() {
    static int users = 0;
    return users;
}

void glfw_error(int code, const char* message) {
    (void)code;
    (void)message;  // reported through glfwInit / glfwCreateWindow failing
}

bool init_glfw() {
    if (glfw_users()++ > 0) return true;
    glfwSetErrorCallback(glfw_error);
    if (glfwInit() == GLFW_TRUE) return true;
    glfw_users() = 0;
    return false;
}

void release_glfw() {
    if (--glfw_users() == 0) glfwTerminate();
}

}  // namespace

struct Window::Impl {
    GLFWwindow* window = nullptr;
    bool resized = false;
    std::map<int, bool> was_down;
    glm::dvec2 last_cursor{0.0};
    bool have_cursor = false;
};

bool Window::display_available() {
    const char* x = std::getenv("DISPLAY");
    const char* wl = std::getenv("WAYLAND_DISPLAY");
    if ((!x || !*x) && (!wl || !*wl)) return false;
    if (!init_glfw()) return false;
    release_glfw();
    return true;
}

std::vector<std::string> Window::required_instance_extensions() {
    if (!init_glfw()) fail("GLFW could not initialise: no display server reachable");
    uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    std::vector<std::string> out(names, names + count);
    release_glfw();
    if (out.empty()) fail("GLFW reports no Vulkan surface support on this display");
    return out;
}

Window::Window(const WindowDesc& desc) : impl_(new Impl) {
    if (!init_glfw()) {
        delete impl_;
        fail(
            "cannot open a window: GLFW could not initialise (no display server; set DISPLAY, "
            "run under xvfb-run, or use headless mode)");
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, desc.resizable ? GLFW_TRUE : GLFW_FALSE);
    impl_->window = glfwCreateWindow(static_cast<int>(desc.width), static_cast<int>(desc.height),
                                     desc.title.c_str(), nullptr, nullptr);
    if (!impl_->window) {
        release_glfw();
        delete impl_;
        fail("cannot create a {}x{} window", desc.width, desc.height);
    }
    glfwSetWindowUserPointer(impl_->window, impl_);
    glfwSetFramebufferSizeCallback(impl_->window, [](GLFWwindow* w, int, int) {
        static_cast<Impl*>(glfwGetWindowUserPointer(w))->resized = true;
    });
}

Window::~Window() {
    glfwDestroyWindow(impl_->window);
    release_glfw();
    delete impl_;
}

VkSurfaceKHR Window::create_surface(VkInstance instance) const {
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    ENG_VK_CHECK_NAMED(glfwCreateWindowSurface(instance, impl_->window, nullptr, &surface),
                       "window surface");
    return surface;
}

bool Window::should_close() const {
    return glfwWindowShouldClose(impl_->window);
}
void Window::request_close() {
    glfwSetWindowShouldClose(impl_->window, GLFW_TRUE);
}
GLFWwindow* Window::glfw_window() const {
    return impl_->window;
}
void Window::poll_events() {
    glfwPollEvents();
}
void Window::set_title(const std::string& title) {
    glfwSetWindowTitle(impl_->window, title.c_str());
}

void Window::set_size(uint32_t width, uint32_t height) {
    glfwSetWindowSize(impl_->window, static_cast<int>(width), static_cast<int>(height));
}

VkExtent2D Window::framebuffer_size() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(impl_->window, &w, &h);
    return {static_cast<uint32_t>(w), static_cast<uint32_t>(h)};
}

bool Window::take_resized() {
    const bool r = impl_->resized;
    impl_->resized = false;
    return r;
}

bool Window::minimized() const {
    const VkExtent2D e = framebuffer_size();
    return e.width == 0 || e.height == 0;
}

bool Window::key_down(int key) const {
    return glfwGetKey(impl_->window, key) == GLFW_PRESS;
}

bool Window::key_pressed(int key) {
    const bool down = key_down(key);
    bool& was = impl_->was_down[key];
    const bool pressed = down && !was;
    was = down;
    return pressed;
}

bool Window::mouse_down(int button) const {
    return glfwGetMouseButton(impl_->window, button) == GLFW_PRESS;
}

glm::vec2 Window::take_cursor_delta() {
    glm::dvec2 p;
    glfwGetCursorPos(impl_->window, &p.x, &p.y);
    const glm::dvec2 d = impl_->have_cursor ? p - impl_->last_cursor : glm::dvec2(0.0);
    impl_->last_cursor = p;
    impl_->have_cursor = true;
    return glm::vec2(d);
}

}  // namespace eng::platform
