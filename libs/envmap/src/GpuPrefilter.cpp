#include "arlight/envmap/GpuPrefilter.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <span>
#include <vector>

#include "arlight/envmap/Projection.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/Gl.h"
#include "arlight/gpu/ShaderLibrary.h"

namespace arlight::gpu::embedded {
std::span<const EmbeddedShader> arlight_envmap_gpu();
}

namespace arlight::envmap {

namespace {

// Direction of GL cube face texel (s, t) (t = 0 is the first row uploaded), per the GL specification's
// face table; filling each GL face this way makes texture(cube, d) return the radiance from d (cube.glsl
// has the same on the GPU).
glm::vec3 glCubeDirection(int face, float s, float t) {
    const float sc = 2.0f * s - 1.0f, tc = 2.0f * t - 1.0f;
    switch (face) {
        case 0:
            return {1.0f, -tc, -sc};
        case 1:
            return {-1.0f, -tc, sc};
        case 2:
            return {sc, 1.0f, tc};
        case 3:
            return {sc, -1.0f, -tc};
        case 4:
            return {sc, -tc, 1.0f};
        default:
            return {-sc, -tc, -1.0f};
    }
}

// The GL face and face point (s, t) of direction d: the inverse of glCubeDirection (major axis).
int glCubeFace(const glm::vec3& d, float& s, float& t) {
    const glm::vec3 a = glm::abs(d);
    int face;
    float sc, tc, ma;
    if (a.x >= a.y && a.x >= a.z) {
        face = d.x > 0 ? 0 : 1, sc = d.x > 0 ? -d.z : d.z, tc = -d.y, ma = a.x;
    } else if (a.y >= a.z) {
        face = d.y > 0 ? 2 : 3, sc = d.x, tc = d.y > 0 ? d.z : -d.z, ma = a.y;
    } else {
        face = d.z > 0 ? 4 : 5, sc = d.z > 0 ? d.x : -d.x, tc = -d.y, ma = a.z;
    }
    s = 0.5f * (sc / ma + 1.0f);
    t = 0.5f * (tc / ma + 1.0f);
    return face;
}

// A new cube texture of `levels` levels, trilinear.
gpu::Texture createCube(int size, int levels) {
    gpu::Texture tex = gpu::createTexture(GL_TEXTURE_CUBE_MAP);
    glTextureStorage2D(tex.id(), levels, GL_RGBA16F, size, size);
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAX_LEVEL, levels - 1);
    return tex;
}

struct BaseProgram {  // level 0: the lat-long map resampled into the faces
    gpu::Program program;
    gpu::Uniform<int> size, k;
    explicit BaseProgram(const gpu::ShaderLibrary& lib)
        : program(lib.build({"prefilter_base.comp"})), size(program.id(), "uSize"), k(program.id(), "uK") {}
};
struct MipProgram {  // the source's 2 x 2 mip chain
    gpu::Program program;
    gpu::Uniform<int> size;
    explicit MipProgram(const gpu::ShaderLibrary& lib)
        : program(lib.build({"prefilter_mip.comp"})), size(program.id(), "uSize") {}
};
struct GgxProgram {  // one roughness level
    gpu::Program program;
    gpu::Uniform<int> size, samples;
    gpu::Uniform<float> alpha, baseTexelSolidAngle, maxLod;
    explicit GgxProgram(const gpu::ShaderLibrary& lib)
        : program(lib.build({"prefilter_ggx.comp"})),
          size(program.id(), "uSize"),
          samples(program.id(), "uSamples"),
          alpha(program.id(), "uAlpha"),
          baseTexelSolidAngle(program.id(), "uBaseTexelSolidAngle"),
          maxLod(program.id(), "uMaxLod") {}
};

gpu::ShaderLibrary library() {
    gpu::ShaderLibrary lib;
    lib.add(gpu::embedded::arlight_envmap_gpu());
    return lib;
}

}  // namespace

struct GpuPrefilter::Impl {
    gpu::ShaderLibrary shaders = library();
    BaseProgram base{shaders};
    MipProgram mip{shaders};
    GgxProgram ggx{shaders};
    gpu::Texture source;  // the radiance as a cube with its mip chain
    int sourceSize = 0;
    gpu::Texture cube;
    int size = 0, levels = 0;
    void resampleSource(unsigned texture, int width, int height, int maxLevels);
    void filterLevels(int samples, int maxLevels);
};

GpuPrefilter::GpuPrefilter() : mImpl(std::make_unique<Impl>()) {
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
}

GpuPrefilter::~GpuPrefilter() = default;

// Level 0 of the source: the radiance resampled into the faces (k x k samples per texel, as
// envmap::toCubeFaces), then its mip chain.
void GpuPrefilter::Impl::resampleSource(unsigned texture, int width, int height, int maxLevels) {
    const double texelsPerFaceTexel = static_cast<double>(width) * height / (6.0 * size * size);
    const int k = std::clamp(static_cast<int>(std::ceil(std::sqrt(texelsPerFaceTexel) * 1.5)), 1, 8);
    glUseProgram(base.program.id());
    base.size.set(size);
    base.k.set(k);
    glBindTextureUnit(0, texture);
    glBindImageTexture(0, source.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
    const GLuint groups = static_cast<GLuint>((size + 7) / 8);
    glDispatchCompute(groups, groups, 6);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                    GL_TEXTURE_UPDATE_BARRIER_BIT);
    glUseProgram(mip.program.id());
    for (int level = 1; level < maxLevels; ++level) {
        const int n = std::max(1, size >> level);
        mip.size.set(n);
        glBindImageTexture(1, source.id(), level - 1, GL_TRUE, 0, GL_READ_ONLY, GL_RGBA16F);
        glBindImageTexture(0, source.id(), level, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
        const GLuint g = static_cast<GLuint>((n + 7) / 8);
        glDispatchCompute(g, g, 6);
        glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
    }
}

// Level 0 is the source's; levels 1 ..: GGX lobes read from the source's mip chain.
void GpuPrefilter::Impl::filterLevels(int samples, int maxLevels) {
    glCopyImageSubData(source.id(), GL_TEXTURE_CUBE_MAP, 0, 0, 0, 0, cube.id(), GL_TEXTURE_CUBE_MAP, 0, 0, 0,
                       0, size, size, 6);
    glUseProgram(ggx.program.id());
    glBindTextureUnit(0, source.id());
    ggx.samples.set(std::max(1, samples));
    ggx.baseTexelSolidAngle.set(static_cast<float>(4.0 * 3.14159265358979323846 / (6.0 * size * size)));
    ggx.maxLod.set(static_cast<float>(maxLevels - 1));
    for (int level = 1; level < levels; ++level) {
        const float roughness = static_cast<float>(level) / static_cast<float>(levels - 1);
        const int n = std::max(1, size >> level);
        ggx.size.set(n);
        ggx.alpha.set(std::max(roughness * roughness, 1e-4f));
        glBindImageTexture(0, cube.id(), level, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
        const GLuint g = static_cast<GLuint>((n + 7) / 8);
        glDispatchCompute(g, g, 6);
    }
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

void GpuPrefilter::build(unsigned texture, int width, int height, int size, int levels, int samples) {
    Impl& m = *mImpl;
    const int maxLevels = 1 + static_cast<int>(std::log2(size));
    levels = std::clamp(levels, 1, maxLevels);
    if (!m.source.id() || m.sourceSize != size) {
        m.source = createCube(size, maxLevels);
        m.sourceSize = size;
    }
    if (!m.cube.id() || m.size != size || m.levels != levels) {
        m.cube = createCube(size, levels);
        m.size = size, m.levels = levels;
    }
    m.resampleSource(texture, width, height, maxLevels);
    m.filterLevels(samples, maxLevels);
}

void GpuPrefilter::upload(const PrefilteredCube& cube) {
    Impl& m = *mImpl;
    const int levels = static_cast<int>(cube.levels.size());
    const int size = cube.levels.at(0)[0].width();
    m.cube = createCube(size, levels);
    m.size = size, m.levels = levels;
    for (int level = 0; level < levels; ++level) {
        const CubeLevel& faces = cube.levels[static_cast<std::size_t>(level)];
        const int n = faces[0].width();
        std::vector<glm::vec4> texels(static_cast<std::size_t>(n * n));
        for (int face = 0; face < 6; ++face) {
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec3 d =
                        glCubeDirection(face, (static_cast<float>(x) + 0.5f) / static_cast<float>(n),
                                        (static_cast<float>(y) + 0.5f) / static_cast<float>(n));
                    float s, t;
                    const CubeFace f = directionToCubeFace(glm::normalize(d), s, t);
                    const int sx = std::min(static_cast<int>(s * static_cast<float>(n)), n - 1),
                              sy = std::min(static_cast<int>(t * static_cast<float>(n)), n - 1);
                    texels[static_cast<std::size_t>(y * n + x)] =
                        glm::vec4(faces[static_cast<std::size_t>(f)].at(sx, sy), 1.0f);
                }
            glTextureSubImage3D(m.cube.id(), level, 0, 0, face, n, n, 1, GL_RGBA, GL_FLOAT, texels.data());
        }
    }
    gpu::checkGlError("envmap::GpuPrefilter::upload");
}

PrefilteredCube GpuPrefilter::read() const {
    const Impl& m = *mImpl;
    PrefilteredCube out;
    for (int level = 0; level < m.levels; ++level) {
        const int n = std::max(1, m.size >> level);
        std::vector<glm::vec4> gl(static_cast<std::size_t>(n) * n * 6);
        glGetTextureImage(m.cube.id(), level, GL_RGBA, GL_FLOAT,
                          static_cast<GLsizei>(gl.size() * sizeof(glm::vec4)), gl.data());
        CubeLevel faces;
        for (int f = 0; f < 6; ++f) {
            ImageRGB img(n, n);
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    // The same texel of GL's face layout: the upload's remapping, inverted.
                    const glm::vec3 d = cubeFaceDirection(
                        static_cast<CubeFace>(f), (static_cast<float>(x) + 0.5f) / static_cast<float>(n),
                        (static_cast<float>(y) + 0.5f) / static_cast<float>(n));
                    float s = 0, t = 0;
                    const int g = glCubeFace(glm::normalize(d), s, t);
                    const int gx = std::min(static_cast<int>(s * static_cast<float>(n)), n - 1),
                              gy = std::min(static_cast<int>(t * static_cast<float>(n)), n - 1);
                    img.at(x, y) = glm::vec3(gl[(static_cast<std::size_t>(g) * n + gy) * n + gx]);
                }
            faces[static_cast<std::size_t>(f)] = std::move(img);
        }
        out.levels.push_back(std::move(faces));
    }
    return out;
}

unsigned GpuPrefilter::cube() const {
    return mImpl->cube.id();
}
int GpuPrefilter::levels() const {
    return mImpl->levels;
}
int GpuPrefilter::size() const {
    return mImpl->size;
}

}  // namespace arlight::envmap
