// `--at FRAME:ACTION=ARGUMENT`: what a script does at a frame.
#include <cstdio>
#include <cstdlib>
#include <map>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "Viewer.h"
#include "arlight/core/Error.h"

namespace arlight::tool {

std::vector<ScriptEvent> parseScript(const std::vector<std::string>& at) {
    std::vector<ScriptEvent> script;
    for (const std::string& a : at) {
        ScriptEvent e;
        const std::size_t colon = a.find(':'), eq = a.find('=', colon == std::string::npos ? 0 : colon);
        if (colon == std::string::npos || eq == std::string::npos)
            throw Error("--at: expected FRAME:ACTION=ARGUMENT, got '" + a + "'");
        e.frame = std::atoi(a.substr(0, colon).c_str());
        e.action = a.substr(colon + 1, eq - colon - 1);
        e.argument = a.substr(eq + 1);
        if (e.action != "resize" && e.action != "drop" && e.action != "set" && e.action != "key")
            throw Error("--at: the action is resize, drop, set or key, got '" + e.action + "'");
        script.push_back(e);
    }
    return script;
}

void Viewer::runScript(int frame) {
    for (const ScriptEvent& e : mScript) {
        if (e.frame != frame) continue;
        if (e.action == "resize") {
            int w = 0, h = 0;
            char x = 0;
            if (std::sscanf(e.argument.c_str(), "%d%c%d", &w, &x, &h) != 3 || w < 1 || h < 1)
                throw Error("--at resize: expected WxH, got '" + e.argument + "'");
            glfwSetWindowSize(mWindow, w, h);
        } else if (e.action == "drop") {
            drop({e.argument});
        } else if (e.action == "set") {
            applySetting(e.argument);
        } else if (e.action == "key") {
            const std::map<std::string, int> keys = {
                {"S", GLFW_KEY_S}, {"R", GLFW_KEY_R}, {"H", GLFW_KEY_H}, {"ESC", GLFW_KEY_ESCAPE}};
            const auto it = keys.find(e.argument);
            if (it == keys.end()) throw Error("--at key: one of S, R, H, ESC, got '" + e.argument + "'");
            onKey(it->second, GLFW_PRESS);
        }
    }
}

}  // namespace arlight::tool
