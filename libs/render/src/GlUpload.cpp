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

gpu::Texture uploadTexture2D(const io::TextureRef& ref) {
    gpu::Texture tex = uploadTexture2D(*ref.image, ref.mipmaps);
    const auto wrap = [](io::Wrap w) {
        return w == io::Wrap::ClampToEdge      ? GL_CLAMP_TO_EDGE
               : w == io::Wrap::MirroredRepeat ? GL_MIRRORED_REPEAT
                                               : GL_REPEAT;
    };
    glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_S, wrap(ref.wrapS));
    glTextureParameteri(tex.id(), GL_TEXTURE_WRAP_T, wrap(ref.wrapT));
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER,
                        ref.magFilter == io::Filter::Nearest ? GL_NEAREST : GL_LINEAR);
    const bool nearest = ref.minFilter == io::Filter::Nearest;
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER,
                        ref.mipmaps ? (nearest ? GL_NEAREST_MIPMAP_LINEAR : GL_LINEAR_MIPMAP_LINEAR)
                                    : (nearest ? GL_NEAREST : GL_LINEAR));
    return tex;
}

StaticAttributes StaticAttributes::of(const io::Mesh& mesh) {
    return {mesh.uvs, mesh.uvs1, mesh.tangents, mesh.colors};
}

std::vector<float> interleaveVertices(std::span<const glm::vec3> positions,
                                      std::span<const glm::vec3> normals, const StaticAttributes& a) {
    std::vector<float> out;
    out.reserve(positions.size() * kVertexFloats);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const glm::vec3 p = positions[i], n = normals[i];
        const glm::vec2 uv = i < a.uvs.size() ? a.uvs[i] : glm::vec2(0.0f);
        const glm::vec2 uv1 = i < a.uvs1.size() ? a.uvs1[i] : uv;
        const glm::vec4 t = i < a.tangents.size() ? a.tangents[i] : glm::vec4(1, 0, 0, 1);
        const glm::vec4 c = i < a.colors.size() ? a.colors[i] : glm::vec4(1.0f);
        out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y, uv1.x, uv1.y, t.x, t.y, t.z, t.w,
                               c.r, c.g, c.b, c.a});
    }
    return out;
}

gpu::VertexArray meshVertexArray(GLuint vertices, GLuint indices) {
    gpu::VertexArray vao = gpu::createVertexArray();
    const GLuint id = vao.id();
    glVertexArrayVertexBuffer(id, 0, vertices, 0, kVertexFloats * sizeof(float));
    glVertexArrayElementBuffer(id, indices);
    // (attribute, components, offset in floats)
    const int layout[][3] = {{0, 3, 0}, {1, 3, 3}, {2, 2, 6}, {4, 2, 8}, {5, 4, 10}, {6, 4, 14}};
    for (const auto& [attribute, components, offset] : layout) {
        const GLuint a = static_cast<GLuint>(attribute);
        glEnableVertexArrayAttrib(id, a);
        glVertexArrayAttribFormat(id, a, components, GL_FLOAT, GL_FALSE,
                                  static_cast<GLuint>(offset) * sizeof(float));
        glVertexArrayAttribBinding(id, a, 0);
    }
    glVertexArrayAttribFormat(id, 3, 1, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(id, 3, 1);
    glVertexArrayAttribFormat(id, 7, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(id, 7, 2);
    glVertexArrayAttribFormat(id, 8, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(id, 8, 3);
    glVertexArrayAttribFormat(id, 9, 4, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(id, 9, 4);
    return vao;
}

}  // namespace arlight::render
