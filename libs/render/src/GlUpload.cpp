#include "GlUpload.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace arlight::render {

envmap::EnvMap toLatLong(const envmap::EnvMap& e) {
    if (e.projection() == envmap::Projection::LatLong) return e;
    const int width = std::clamp(
        e.projection() == envmap::Projection::HorizontalCross ? e.width() : 2 * e.width(), 64, 8192);
    return e.convert(envmap::Projection::LatLong, width);
}

void uploadEnvironment(const envmap::EnvMap& e, gpu::Texture& tex) {
    std::vector<glm::vec4> rgba(static_cast<std::size_t>(e.width()) * e.height());
    for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = glm::vec4(e.image().data()[i], 1.0f);
    GLint w = 0, h = 0;
    if (tex.id()) {
        glGetTextureLevelParameteriv(tex.id(), 0, GL_TEXTURE_WIDTH, &w);
        glGetTextureLevelParameteriv(tex.id(), 0, GL_TEXTURE_HEIGHT, &h);
    }
    if (!tex.id() || w != e.width() || h != e.height()) {
        tex = gpu::createTexture(GL_TEXTURE_2D);
        glTextureStorage2D(tex.id(), 1, GL_RGBA32F, e.width(), e.height());
        glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glTextureSubImage2D(tex.id(), 0, 0, 0, e.width(), e.height(), GL_RGBA, GL_FLOAT, rgba.data());
}

gpu::Texture uploadTexture2D(const ImageRGBA& img, bool mipmaps) {
    gpu::Texture tex = gpu::createTexture(GL_TEXTURE_2D);
    const int levels =
        mipmaps ? 1 + static_cast<int>(std::floor(std::log2(std::max(img.width(), img.height())))) : 1;
    glTextureStorage2D(tex.id(), levels, GL_RGBA16F, img.width(), img.height());
    glTextureSubImage2D(tex.id(), 0, 0, 0, img.width(), img.height(), GL_RGBA, GL_FLOAT, img.data());
    if (mipmaps) glGenerateTextureMipmap(tex.id());
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_T, GL_REPEAT);
    return tex;
}

std::vector<float> interleaveVertices(std::span<const glm::vec3> positions,
                                      std::span<const glm::vec3> normals, std::span<const glm::vec2> uvs) {
    std::vector<float> out;
    out.reserve(positions.size() * 8);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const glm::vec3 p = positions[i], n = normals[i];
        const glm::vec2 uv = i < uvs.size() ? uvs[i] : glm::vec2(0.0f);
        out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
    }
    return out;
}

gpu::VertexArray meshVertexArray(GLuint vertices, GLuint indices) {
    gpu::VertexArray vao = gpu::createVertexArray();
    const GLuint id = vao.id();
    glVertexArrayVertexBuffer(id, 0, vertices, 0, 8 * sizeof(float));
    glVertexArrayElementBuffer(id, indices);
    for (GLuint a = 0; a < 3; ++a) {
        glEnableVertexArrayAttrib(id, a);
        glVertexArrayAttribFormat(id, a, a == 2 ? 2 : 3, GL_FLOAT, GL_FALSE, a * 3 * sizeof(float));
        glVertexArrayAttribBinding(id, a, 0);
    }
    glVertexArrayAttribFormat(id, 3, 1, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(id, 3, 1);
    return vao;
}

}  // namespace arlight::render
