#include "arlight/gpu/Gl.h"

#include <glm/gtc/type_ptr.hpp>
#include <string>

#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"

namespace arlight::gpu {

void setUniformAt(GLuint p, GLint loc, float v) {
    glProgramUniform1f(p, loc, v);
}
void setUniformAt(GLuint p, GLint loc, int v) {
    glProgramUniform1i(p, loc, v);
}
void setUniformAt(GLuint p, GLint loc, unsigned v) {
    glProgramUniform1ui(p, loc, v);
}
void setUniformAt(GLuint p, GLint loc, const glm::vec2& v) {
    glProgramUniform2fv(p, loc, 1, glm::value_ptr(v));
}
void setUniformAt(GLuint p, GLint loc, const glm::vec3& v) {
    glProgramUniform3fv(p, loc, 1, glm::value_ptr(v));
}
void setUniformAt(GLuint p, GLint loc, const glm::vec4& v) {
    glProgramUniform4fv(p, loc, 1, glm::value_ptr(v));
}
void setUniformAt(GLuint p, GLint loc, const glm::mat3& m) {
    glProgramUniformMatrix3fv(p, loc, 1, GL_FALSE, glm::value_ptr(m));
}
void setUniformAt(GLuint p, GLint loc, const glm::mat4& m) {
    glProgramUniformMatrix4fv(p, loc, 1, GL_FALSE, glm::value_ptr(m));
}
void setUniformArrayAt(GLuint p, GLint loc, const float* v, GLsizei n) {
    glProgramUniform1fv(p, loc, n, v);
}
void setUniformArrayAt(GLuint p, GLint loc, const int* v, GLsizei n) {
    glProgramUniform1iv(p, loc, n, v);
}
void setUniformArrayAt(GLuint p, GLint loc, const glm::vec2* v, GLsizei n) {
    glProgramUniform2fv(p, loc, n, glm::value_ptr(*v));
}
void setUniformArrayAt(GLuint p, GLint loc, const glm::vec3* v, GLsizei n) {
    glProgramUniform3fv(p, loc, n, glm::value_ptr(*v));
}
void setUniformArrayAt(GLuint p, GLint loc, const glm::vec4* v, GLsizei n) {
    glProgramUniform4fv(p, loc, n, glm::value_ptr(*v));
}
void setUniformArrayAt(GLuint p, GLint loc, const glm::mat3* m, GLsizei n) {
    glProgramUniformMatrix3fv(p, loc, n, GL_FALSE, glm::value_ptr(*m));
}
void setUniformArrayAt(GLuint p, GLint loc, const glm::mat4* m, GLsizei n) {
    glProgramUniformMatrix4fv(p, loc, n, GL_FALSE, glm::value_ptr(*m));
}

Buffer createBuffer(std::size_t bytes, const void* data, GLbitfield flags) {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    glNamedBufferStorage(id, static_cast<GLsizeiptr>(bytes), data, flags);
    return Buffer(id);
}

Texture createTexture(GLenum target) {
    GLuint id = 0;
    glCreateTextures(target, 1, &id);
    return Texture(id);
}

Framebuffer createFramebuffer() {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    return Framebuffer(id);
}

VertexArray createVertexArray() {
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    return VertexArray(id);
}

Sampler createSampler(GLenum filter, GLenum wrap) {
    GLuint id = 0;
    glCreateSamplers(1, &id);
    glSamplerParameteri(id, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(filter));
    glSamplerParameteri(id, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(filter));
    glSamplerParameteri(id, GL_TEXTURE_WRAP_S, static_cast<GLint>(wrap));
    glSamplerParameteri(id, GL_TEXTURE_WRAP_T, static_cast<GLint>(wrap));
    const float border[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    glSamplerParameterfv(id, GL_TEXTURE_BORDER_COLOR, border);
    return Sampler(id);
}

void checkFramebuffer(GLuint fbo, const char* what) {
    const GLenum status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
    if (status == GL_FRAMEBUFFER_COMPLETE) return;
    // An attachment the driver could not allocate shows as an incomplete attachment, with an error queued.
    const GLenum error = glGetError();
    const std::string why =
        error == GL_OUT_OF_MEMORY                         ? "out of GPU memory"
        : status == GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT  ? "an attachment could not be allocated"
        : status == GL_FRAMEBUFFER_UNSUPPORTED            ? "its formats are not supported together"
        : status == GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE ? "its attachments differ in samples"
                                                          : "status " + glEnumName(status);
    throw Error(std::string("framebuffer '") + what + "' is incomplete: " + why);
}

GpuTimer::GpuTimer() {
    GLuint id = 0;
    glCreateQueries(GL_TIME_ELAPSED, 1, &id);
    mQuery = Query(id);
}

void GpuTimer::begin() {
    glBeginQuery(GL_TIME_ELAPSED, mQuery.id());
}
void GpuTimer::end() {
    glEndQuery(GL_TIME_ELAPSED);
}

double GpuTimer::milliseconds() {
    GLuint64 ns = 0;
    glGetQueryObjectui64v(mQuery.id(), GL_QUERY_RESULT, &ns);
    return static_cast<double>(ns) * 1e-6;
}

}  // namespace arlight::gpu
