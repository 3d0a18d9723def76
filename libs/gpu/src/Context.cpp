#include "arlight/gpu/Context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "arlight/core/Error.h"
#include "arlight/core/Log.h"

namespace arlight::gpu {

struct HeadlessContext::Egl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
};

namespace {

std::mutex gDebugMutex;
std::vector<std::string> gDebugErrors;

void GLAPIENTRY onDebugMessage(GLenum, GLenum type, GLuint, GLenum severity, GLsizei, const GLchar* message,
                               const void*) {
    if (type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH) {
        std::lock_guard lock(gDebugMutex);
        gDebugErrors.emplace_back(message);
        log::warn(std::string("GL: ") + message);
    } else if (severity == GL_DEBUG_SEVERITY_MEDIUM) {
        log::debug(std::string("GL: ") + message);
    }
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const std::string s(list), n(name);
    std::size_t pos = 0;
    while ((pos = s.find(n, pos)) != std::string::npos) {
        const bool startOk = pos == 0 || s[pos - 1] == ' ';
        const bool endOk = pos + n.size() == s.size() || s[pos + n.size()] == ' ';
        if (startOk && endOk) return true;
        pos += n.size();
    }
    return false;
}

// Initialises `display` and creates a 4.5 core context on it; returns an empty string or the reason.
std::string tryDisplay(EGLDisplay display, bool debug, EGLContext& context) {
    if (display == EGL_NO_DISPLAY) return "no display";
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) return "eglInitialize failed";
    if (!eglBindAPI(EGL_OPENGL_API)) return "no desktop OpenGL API";
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    const bool noConfig = hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context");
    if (!noConfig && (!eglChooseConfig(display, configAttribs, &config, 1, &count) || count == 0))
        return "no OpenGL config";
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     4,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                     EGL_CONTEXT_OPENGL_DEBUG,
                                     debug ? EGL_TRUE : EGL_FALSE,
                                     EGL_NONE};
    context =
        eglCreateContext(display, noConfig ? EGL_NO_CONFIG_KHR : config, EGL_NO_CONTEXT, contextAttribs);
    if (context == EGL_NO_CONTEXT) return "no OpenGL 4.5 core context";
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        eglDestroyContext(display, context);
        context = EGL_NO_CONTEXT;
        return "cannot make a surfaceless context current";
    }
    return {};
}

}  // namespace

std::unique_ptr<HeadlessContext> HeadlessContext::create(bool debug, const std::string& platformIn) {
    std::string only = platformIn;
    if (only.empty() && std::getenv("ARLIGHT_EGL_PLATFORM")) only = std::getenv("ARLIGHT_EGL_PLATFORM");
    if (!only.empty() && only != "surfaceless" && only != "device" && only != "default")
        throw Error("EGL platform '" + only + "' is not one of surfaceless, device, default");
    auto wanted = [&](const char* name) { return only.empty() || only == name; };
    std::unique_ptr<HeadlessContext> ctx(new HeadlessContext());
    ctx->mEgl = std::make_unique<Egl>();
    const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    std::string reasons;
    auto attempt = [&](const char* name, EGLDisplay display) {
        if (ctx->mEgl->context != EGL_NO_CONTEXT) return;
        const std::string why = tryDisplay(display, debug, ctx->mEgl->context);
        if (why.empty()) {
            ctx->mEgl->display = display;
            ctx->mPlatform = name;
        } else {
            reasons += std::string(reasons.empty() ? "" : "; ") + name + ": " + why;
            if (display != EGL_NO_DISPLAY) eglTerminate(display);
        }
    };
    if (wanted("surfaceless") && hasExtension(clientExt, "EGL_MESA_platform_surfaceless"))
        attempt("surfaceless",
                eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
    if (wanted("device") && hasExtension(clientExt, "EGL_EXT_platform_device") &&
        hasExtension(clientExt, "EGL_EXT_device_enumeration")) {
        EGLDeviceEXT devices[16];
        EGLint n = 0;
        if (eglQueryDevicesEXT(16, devices, &n))
            for (EGLint i = 0; i < n; ++i)
                attempt("device", eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr));
    }
    if (wanted("default")) attempt("default", eglGetDisplay(EGL_DEFAULT_DISPLAY));
    if (ctx->mEgl->context == EGL_NO_CONTEXT)
        throw Error("cannot create a headless OpenGL 4.5 context (" +
                    (reasons.empty() ? "platform '" + only + "' is not offered" : reasons) + ")");

    ctx->mRenderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    ctx->mVersion = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    if (debug) {
        glEnable(GL_DEBUG_OUTPUT);
        glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        glDebugMessageCallback(onDebugMessage, nullptr);
    }
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    log::debug("EGL platform '" + ctx->mPlatform + "', GL renderer: " + ctx->mRenderer + ", " +
               ctx->mVersion);
    return ctx;
}

HeadlessContext::~HeadlessContext() {
    if (!mEgl) return;
    if (mEgl->display != EGL_NO_DISPLAY) {
        eglMakeCurrent(mEgl->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (mEgl->context != EGL_NO_CONTEXT) eglDestroyContext(mEgl->display, mEgl->context);
        eglTerminate(mEgl->display);
    }
}

void HeadlessContext::makeCurrent() {
    eglMakeCurrent(mEgl->display, EGL_NO_SURFACE, EGL_NO_SURFACE, mEgl->context);
}

std::vector<std::string> HeadlessContext::takeDebugErrors() {
    std::lock_guard lock(gDebugMutex);
    std::vector<std::string> out;
    out.swap(gDebugErrors);
    return out;
}

std::string glEnumName(unsigned int value) {
    switch (value) {
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY (out of GPU memory)";
        default: {
            char hex[16];
            std::snprintf(hex, sizeof hex, "0x%04X", value);
            return hex;
        }
    }
}

bool softwareRenderer() {
    const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string name = r ? r : "";
    return name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos ||
           name.find("SwiftShader") != std::string::npos;
}

void checkGlError(const char* what) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) throw Error(std::string("OpenGL error ") + glEnumName(e) + " in " + what);
}

}  // namespace arlight::gpu
