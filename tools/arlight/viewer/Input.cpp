// Mouse and keys: orbit, pan and zoom the camera; screenshot, reset, panel, quit.
#include <algorithm>
#include <cmath>
#include <cstdio>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "Viewer.h"

namespace arlight::tool {
namespace fs = std::filesystem;

void Viewer::installCallbacks() {
    glfwSetWindowUserPointer(mWindow, this);
    glfwSetMouseButtonCallback(mWindow, [](GLFWwindow* w, int b, int a, int) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onMouseButton(b, a);
    });
    glfwSetCursorPosCallback(mWindow, [](GLFWwindow* w, double x, double y) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onCursor(x, y);
    });
    glfwSetScrollCallback(mWindow, [](GLFWwindow* w, double, double dy) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onScroll(dy);
    });
    glfwSetKeyCallback(mWindow, [](GLFWwindow* w, int k, int, int a, int) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onKey(k, a);
    });
    glfwSetDropCallback(mWindow, [](GLFWwindow* w, int n, const char** paths) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->drop(std::vector<std::string>(paths, paths + n));
    });
}

void Viewer::onMouseButton(int button, int action) {
    if (mImGui && ImGui::GetIO().WantCaptureMouse && action == GLFW_PRESS) return;
    if (action == GLFW_PRESS) {
        mDragButton = button;
        glfwGetCursorPos(mWindow, &mLastX, &mLastY);
    } else if (button == mDragButton) {
        mDragButton = -1;
    }
}

void Viewer::onCursor(double x, double y) {
    const float dx = static_cast<float>(x - mLastX), dy = static_cast<float>(y - mLastY);
    mLastX = x, mLastY = y;
    if (mDragButton < 0) return;
    render::Camera& c = mCamera;
    const glm::vec3 up = glm::normalize(c.up);
    glm::vec3 offset = c.position - c.target;
    const float distance = glm::length(offset);
    if (mDragButton == GLFW_MOUSE_BUTTON_LEFT) {
        // Orbit: yaw about the up axis, pitch about the camera's right axis, never over the pole.
        const glm::vec3 right = glm::normalize(glm::cross(-offset, up));
        offset = glm::vec3(glm::rotate(glm::mat4(1.0f), -0.008f * dx, up) * glm::vec4(offset, 0.0f));
        const glm::vec3 pitched =
            glm::vec3(glm::rotate(glm::mat4(1.0f), -0.008f * dy, right) * glm::vec4(offset, 0.0f));
        if (std::abs(glm::dot(glm::normalize(pitched), up)) < 0.995f) offset = pitched;
        c.position = c.target + offset;
    } else {
        // Pan: target and camera move together in the view plane, as far as the cursor moved at the target.
        const glm::vec3 forward = glm::normalize(-offset), right = glm::normalize(glm::cross(forward, up)),
                        camUp = glm::cross(right, forward);
        int h = 1;
        glfwGetWindowSize(mWindow, nullptr, &h);
        const float perPixel = 2.0f * distance * std::tan(0.5f * c.fovY) / static_cast<float>(std::max(1, h));
        const glm::vec3 move = (-dx * right + dy * camUp) * perPixel;
        c.position += move;
        c.target += move;
    }
}

void Viewer::onScroll(double dy) {
    if (mImGui && ImGui::GetIO().WantCaptureMouse) return;
    render::Camera& c = mCamera;
    const glm::vec3 offset = c.position - c.target;
    c.position = c.target + offset * static_cast<float>(std::pow(0.9, dy));
}

void Viewer::onKey(int key, int action) {
    if (action != GLFW_PRESS) return;
    if (mImGui && ImGui::GetIO().WantCaptureKeyboard) return;
    if (key == GLFW_KEY_S || key == GLFW_KEY_F12) {
        char name[64];
        std::snprintf(name, sizeof name, "arlight-view-%04d.png", mScreenshots++);
        screenshot(mOptions.screenshot.empty() ? fs::path(name) : fs::path(mOptions.screenshot));
    } else if (key == GLFW_KEY_R) {
        resetCamera();
    } else if (key == GLFW_KEY_H || key == GLFW_KEY_TAB) {
        mControls.panel = !mControls.panel;
    } else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
        glfwSetWindowShouldClose(mWindow, GLFW_TRUE);
    }
}

}  // namespace arlight::tool
