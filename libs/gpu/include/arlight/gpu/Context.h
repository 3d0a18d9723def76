#pragma once
// Headless OpenGL 4.5 core context through EGL, with no display: Mesa's surfaceless platform (llvmpipe
// on machines without a GPU), else the EGL device platform (NVIDIA), else the default display; the
// first that gives a 4.5 core context wins and is named in the log. GL debug output is collected so
// that tests can fail on any GL error.

#include <memory>
#include <string>
#include <vector>

namespace arlight::gpu {

class HeadlessContext {
  public:
    /// Creates and makes current a 4.5 core context; throws Error with every platform's failure reason.
    /// `platform` ("surfaceless", "device" or "default") tries that EGL platform alone; empty: the one
    /// the environment variable ARLIGHT_EGL_PLATFORM names, or every platform in the order above.
    static std::unique_ptr<HeadlessContext> create(bool debug = true, const std::string& platform = {});
    ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

    /// Makes this context current on the calling thread.
    void makeCurrent();
    /// EGL platform used ("surfaceless", "device", "default").
    const std::string& platform() const { return mPlatform; }
    /// GL_RENDERER string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
    const std::string& renderer() const { return mRenderer; }
    /// GL_VERSION string.
    const std::string& version() const { return mVersion; }

    /// GL debug messages of type error (and high severity) seen since the last call; clears them.
    std::vector<std::string> takeDebugErrors();

  private:
    HeadlessContext() = default;
    struct Egl;
    std::unique_ptr<Egl> mEgl;
    std::string mPlatform, mRenderer, mVersion;
};

/// Whether the current context's GL renderer is a software rasteriser (llvmpipe, softpipe, SwiftShader),
/// where a pass that is cheap on a GPU can cost more than the same work in C++ on the same cores.
bool softwareRenderer();

/// Throws Error if glGetError reports anything, naming `what`.
void checkGlError(const char* what);
/// An OpenGL error or status by name (GL_OUT_OF_MEMORY, ...), or in hex when it has none here.
std::string glEnumName(unsigned int value);

}  // namespace arlight::gpu
