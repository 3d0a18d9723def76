#pragma once
// RAII owners for OpenGL objects (move-only), created with the GL 4.5 direct-state-access entry points.
// This header includes the GL loader; only gpu/render sources include it, never public lighting headers.

#include <epoxy/gl.h>

#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <utility>

namespace arlight::gpu {

template <void (*Delete)(GLuint)>
class GlHandle {
  public:
    GlHandle() = default;
    explicit GlHandle(GLuint id) : mId(id) {}
    ~GlHandle() { reset(); }
    GlHandle(GlHandle&& o) noexcept : mId(std::exchange(o.mId, 0)) {}
    GlHandle& operator=(GlHandle&& o) noexcept {
        if (this != &o) {
            reset();
            mId = std::exchange(o.mId, 0);
        }
        return *this;
    }
    GlHandle(const GlHandle&) = delete;
    GlHandle& operator=(const GlHandle&) = delete;
    /// The GL name (0 when empty).
    GLuint id() const { return mId; }
    /// Deletes the object.
    void reset() {
        if (mId) Delete(mId);
        mId = 0;
    }

  private:
    GLuint mId = 0;
};

namespace detail {
inline void deleteBuffer(GLuint id) {
    glDeleteBuffers(1, &id);
}
inline void deleteTexture(GLuint id) {
    glDeleteTextures(1, &id);
}
inline void deleteFramebuffer(GLuint id) {
    glDeleteFramebuffers(1, &id);
}
inline void deleteRenderbuffer(GLuint id) {
    glDeleteRenderbuffers(1, &id);
}
inline void deleteVertexArray(GLuint id) {
    glDeleteVertexArrays(1, &id);
}
inline void deleteQuery(GLuint id) {
    glDeleteQueries(1, &id);
}
inline void deleteProgram(GLuint id) {
    glDeleteProgram(id);
}
inline void deleteSampler(GLuint id) {
    glDeleteSamplers(1, &id);
}
}  // namespace detail

using Buffer = GlHandle<detail::deleteBuffer>;
using Texture = GlHandle<detail::deleteTexture>;
using Framebuffer = GlHandle<detail::deleteFramebuffer>;
using Renderbuffer = GlHandle<detail::deleteRenderbuffer>;
using VertexArray = GlHandle<detail::deleteVertexArray>;
using Query = GlHandle<detail::deleteQuery>;
using Program = GlHandle<detail::deleteProgram>;
using Sampler = GlHandle<detail::deleteSampler>;

/// A new buffer holding `bytes` bytes (copied from data if not null), immutable storage.
Buffer createBuffer(std::size_t bytes, const void* data, GLbitfield flags = GL_DYNAMIC_STORAGE_BIT);
/// A new texture of the given target (GL_TEXTURE_2D, GL_TEXTURE_CUBE_MAP, ...).
Texture createTexture(GLenum target);
/// A new framebuffer object.
Framebuffer createFramebuffer();
/// A new vertex array object.
VertexArray createVertexArray();
/// A new sampler object with the given min/mag filter and wrap mode on both axes (and a transparent black
/// border, for GL_CLAMP_TO_BORDER).
Sampler createSampler(GLenum filter, GLenum wrap);
/// Sets a uniform at a location of `program` (glProgramUniform*; location -1, a uniform the linker
/// removed, is ignored); the array forms set `count` consecutive elements.
void setUniformAt(GLuint program, GLint location, float v);
void setUniformAt(GLuint program, GLint location, int v);
void setUniformAt(GLuint program, GLint location, unsigned v);
void setUniformAt(GLuint program, GLint location, const glm::vec2& v);
void setUniformAt(GLuint program, GLint location, const glm::vec3& v);
void setUniformAt(GLuint program, GLint location, const glm::vec4& v);
void setUniformAt(GLuint program, GLint location, const glm::mat3& m);
void setUniformAt(GLuint program, GLint location, const glm::mat4& m);
void setUniformArrayAt(GLuint program, GLint location, const float* v, GLsizei count);
void setUniformArrayAt(GLuint program, GLint location, const int* v, GLsizei count);
void setUniformArrayAt(GLuint program, GLint location, const glm::vec2* v, GLsizei count);
void setUniformArrayAt(GLuint program, GLint location, const glm::vec3* v, GLsizei count);
void setUniformArrayAt(GLuint program, GLint location, const glm::vec4* v, GLsizei count);
void setUniformArrayAt(GLuint program, GLint location, const glm::mat3* m, GLsizei count);
void setUniformArrayAt(GLuint program, GLint location, const glm::mat4* m, GLsizei count);

/// A typed uniform of a program: its location looked up once, when the program is built (Magnum's way);
/// set() costs one glProgramUniform call and no string lookup.
template <class T>
class Uniform {
  public:
    Uniform() = default;
    /// Looks `name` up in `program` (a name the linker removed sets nothing).
    Uniform(GLuint program, const char* name)
        : mProgram(program), mLocation(glGetUniformLocation(program, name)) {}
    /// Sets the value.
    void set(const T& v) const { setUniformAt(mProgram, mLocation, v); }
    /// Sets the first `values.size()` elements of an array uniform.
    void set(std::span<const T> values) const {
        if (!values.empty())
            setUniformArrayAt(mProgram, mLocation, values.data(), static_cast<GLsizei>(values.size()));
    }
    /// Whether the program uses the uniform.
    bool active() const { return mLocation >= 0; }

  private:
    GLuint mProgram = 0;
    GLint mLocation = -1;
};

/// Throws Error unless the framebuffer is complete.
void checkFramebuffer(GLuint fbo, const char* what);

/// GPU time of the commands between begin() and end(), by GL_TIME_ELAPSED queries.
class GpuTimer {
  public:
    GpuTimer();
    /// Starts timing.
    void begin();
    /// Stops timing.
    void end();
    /// Elapsed GPU milliseconds of the last begin/end pair (waits for the result).
    double milliseconds();

  private:
    Query mQuery;
};

}  // namespace arlight::gpu
