#include "arlight/render/Renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include "PassTimer.h"
#include "ShaderInterface.h"
#include "arlight/ao/GpuOcclusion.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/ao/Surfels.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/Gl.h"
#include "arlight/gpu/ShaderLibrary.h"
#include "arlight/io/Shapes.h"
#include "arlight/post/GpuPost.h"

namespace arlight::gpu::embedded {
std::span<const EmbeddedShader> arlight_render();
}

namespace arlight::render {

using gpu::setUniform;

namespace {

constexpr int kMaxProjectionGroups = 128;
constexpr std::size_t MAX_SHADER_LIGHTS = shader::MAX_LIGHTS;

// Direction of GL cube face texel (s, t) (t = 0 is the first row uploaded), per the GL specification's
// face table; filling each GL face this way makes texture(cube, d) return the radiance from d.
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

// A lat-long copy of any environment at a resolution that keeps its detail (the GPU reads lat-long).
envmap::EnvMap toLatLong(const envmap::EnvMap& e) {
    if (e.projection() == envmap::Projection::LatLong) return e;
    const int width = std::clamp(
        e.projection() == envmap::Projection::HorizontalCross ? e.width() : 2 * e.width(), 64, 8192);
    return e.convert(envmap::Projection::LatLong, width);
}

// Uploads a lat-long environment as an RGBA32F texture (wrapping in u), reusing `tex` when the size matches.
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

// A vertex array over interleaved (position, normal, uv) vertices at binding 0, and attribute 3, the
// per-vertex accessibility, at binding 1 (its buffer is bound later).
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

struct GpuMaterial {
    glm::vec4 baseColor{1.0f};
    float metallic = 0.0f, roughness = 0.5f, reflectance = 0.5f;
    gpu::Texture baseColorTex, metalRoughTex;
};

// One shadowed light's map placement: an orthographic view along the light, fitted to the casters'
// bounding sphere (centre c, radius r) with a margin for the penumbra; depth from the plane r in front
// of c to `range` behind it.
struct ShadowView {
    glm::mat4 viewProj{1.0f};  // world -> clip
    glm::mat4 toMap{1.0f};     // world -> (u, v, depth) in [0, 1]
    glm::mat3 rotation{1.0f};  // world -> light view axes
    float extent = 1.0f, range = 1.0f, tanHalfAngle = 0.0f, texel = 0.0f;
};

ShadowView fitShadowView(const glm::vec3& towardLight, double halfAngle, const glm::vec3& centre,
                         float radius, float sceneRadius, int mapSize) {
    ShadowView s;
    const glm::vec3 up =
        std::abs(towardLight.y) > 0.99f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    const glm::mat4 view = glm::lookAt(centre + towardLight * radius, centre, up);
    s.tanHalfAngle = static_cast<float>(std::tan(std::min(halfAngle, 1.2)));
    // Penumbrae reach at most the receivers' distance times tan(s) past the casters' footprint.
    const float half = radius + std::min(2.0f * radius * s.tanHalfAngle, radius);
    s.range = radius + sceneRadius + radius;
    const glm::mat4 proj = glm::ortho(-half, half, -half, half, 0.0f, s.range);
    s.viewProj = proj * view;
    const glm::mat4 bias =
        glm::translate(glm::mat4(1.0f), glm::vec3(0.5f)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
    s.toMap = bias * s.viewProj;
    s.rotation = glm::mat3(view);
    s.extent = 2.0f * half;
    s.texel = s.extent / static_cast<float>(mapSize);
    return s;
}

}  // namespace

struct Renderer::Impl {
    gpu::ShaderLibrary shaders;
    gpu::Program shUniform, shExact, shReduce, background, mesh, meshCatcher, display, shadowDepth,
        prefilterBase, prefilterMip, prefilterGgx;
    gpu::VertexArray emptyVao;
    gpu::Texture envTex, residualTex, cubeTex, dfgTex, whiteTex;
    gpu::Texture sourceCube;  // per-frame prefilter: the residual as a cube with its mip chain
    int sourceCubeSize = 0, cubeSize = 0, cubeLevels = 0;
    void prefilterOnGpu();
    float shTimeConstant = 0.0f;  // seconds; 0: no temporal smoothing
    bool shProjected = false;     // the coefficient buffer holds a projection to blend with
    gpu::Buffer partials, coeffs;
    envmap::EnvMap env, residual;
    std::vector<sh::Light> lights;
    envmap::PrefilteredCube cube;
    Image<glm::vec2> dfgTable;
    EnvironmentSettings envSettings;
    ShMethod method = ShMethod::Exact;
    int uniformN = 32;
    glm::vec3 window{1.0f};
    int projectionGroups = 1;

    gpu::VertexArray meshVao;
    gpu::Buffer vertices, indices;
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> meshIndices;

    // Ambient occlusion: surfels in world space, recomputed when the mesh or the options change.
    AoOptions aoOptions;
    std::optional<ao::Surfels> surfels;
    bool aoDirty = true;
    std::unique_ptr<ao::GpuOcclusion> gpuAo;
    ao::Occlusion cpuAo;
    gpu::Buffer cpuAoBuffer;  // per-vertex floats from the CPU path
    std::vector<float> cpuAoValues;
    void uploadVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);
    std::vector<io::Primitive> primitives;
    std::vector<GpuMaterial> materials;
    std::optional<MaterialOverride> override_;
    glm::mat4 model{1.0f};
    glm::vec3 boundsCentre{0.0f};  // world bounding sphere of the object (shadow map fit)
    float boundsRadius = 0.0f;
    void updateBounds(std::span<const glm::vec3> world);

    // Ground receiver.
    std::optional<GroundPlane> ground;
    gpu::VertexArray groundVao;
    gpu::Buffer groundVertices, groundIndices, groundAoBuffer;
    GLsizei groundIndexCount = 0;
    std::vector<glm::vec3> groundLocal, groundNormals;  // grid (or proxy) vertices and normals, ground space
    std::vector<float> groundAo;
    bool groundAoDirty = true;
    glm::mat4 groundModel() const {
        if (ground && ground->proxy) return glm::mat4(1.0f);  // a proxy is in world coordinates
        return glm::translate(glm::mat4(1.0f),
                              glm::vec3(boundsCentre.x, ground ? ground->height : 0.0f, boundsCentre.z));
    }
    void computeGroundAo();

    // Background plate (AR).
    gpu::Program backgroundPlate;
    gpu::Texture plateTex;
    int plateWidth = 0, plateHeight = 0;

    // Shadow maps: one layer per shadowed light.
    ShadowSettings shadowSettings;
    gpu::Texture shadowTex;
    gpu::Sampler shadowDepthSampler, shadowCompareSampler;
    std::vector<gpu::Framebuffer> shadowFbos;
    int shadowTexSize = 0;
    std::vector<ShadowView> shadowViews;
    bool shadowsDirty = true;  // the casters, lights or settings changed since the maps were drawn
    void renderShadowMaps(const glm::mat3& toEnv);

    // What drawFrame draws: the composite, or one of renderPasses' layers.
    enum class Pass { Composite, Object, Shadow };
    Pass pass = Pass::Composite;

    int width = 0, height = 0, samples = 1;
    gpu::Framebuffer msaaFbo, resolveFbo, displayFbo, depthFbo;
    gpu::Renderbuffer depthResolved;
    gpu::Renderbuffer msaaColor, msaaDepth;
    gpu::Texture resolveTex, displayTex;

    PassTimer timer;
    // Post chain.
    std::optional<post::PostSettings> postSettings;
    std::unique_ptr<post::GpuPost> gpuPost;
    bool postDone = false;
    // The display pass: the frame encoded to 8-bit sRGB in displayTex.
    void encodeDisplay(float exposureEv);
};

Renderer::Renderer() : mImpl(std::make_unique<Impl>()) {
    Impl& m = *mImpl;
    m.shaders.add(gpu::embedded::arlight_render());
    shader::defineConstants(m.shaders);
    m.shUniform = m.shaders.build({"sh_project.comp"}, {"UNIFORM"});
    m.shExact = m.shaders.build({"sh_project.comp"});
    m.shReduce = m.shaders.build({"sh_reduce.comp"});
    m.background = m.shaders.build({"background.vert", "background.frag"});
    m.backgroundPlate = m.shaders.build({"background.vert", "background.frag"}, {"PLATE"});
    m.mesh = m.shaders.build({"mesh.vert", "mesh.frag"});
    m.meshCatcher = m.shaders.build({"mesh.vert", "mesh.frag"}, {"CATCHER"});
    m.display = m.shaders.build({"fullscreen.vert", "display.frag"});
    m.shadowDepth = m.shaders.build({"shadow.vert", "shadow.frag"});
    m.prefilterBase = m.shaders.build({"prefilter_base.comp"});
    m.prefilterMip = m.shaders.build({"prefilter_mip.comp"});
    m.prefilterGgx = m.shaders.build({"prefilter_ggx.comp"});
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);

    m.shadowDepthSampler = gpu::createSampler(GL_NEAREST, GL_CLAMP_TO_EDGE);
    m.shadowCompareSampler = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(m.shadowCompareSampler.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glSamplerParameteri(m.shadowCompareSampler.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    m.emptyVao = gpu::createVertexArray();
    m.partials = gpu::createBuffer(sizeof(float) * 4 * 9 * kMaxProjectionGroups, nullptr, 0);
    m.coeffs = gpu::createBuffer(sizeof(float) * 4 * 18, nullptr, GL_DYNAMIC_STORAGE_BIT);

    // Split-sum DFG table (CPU, once).
    m.dfgTable = envmap::dfgTable(64, 512);
    m.dfgTex = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(m.dfgTex.id(), 1, GL_RG32F, 64, 64);
    glTextureSubImage2D(m.dfgTex.id(), 0, 0, 0, 64, 64, GL_RG, GL_FLOAT, m.dfgTable.data());
    glTextureParameteri(m.dfgTex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(m.dfgTex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(m.dfgTex.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(m.dfgTex.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    m.whiteTex = uploadTexture2D(ImageRGBA(1, 1, glm::vec4(1.0f)), false);
    gpu::checkGlError("Renderer setup");
}

Renderer::~Renderer() = default;

void Renderer::resize(int width, int height, int samples) {
    Impl& m = *mImpl;
    GLint maxSize = 0, maxSamples = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    if (width < 1 || height < 1)
        throw Error("frame size " + std::to_string(width) + "x" + std::to_string(height) + " is empty");
    if (width > maxSize || height > maxSize)
        throw Error("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                    " exceeds the GPU's limit of " + std::to_string(maxSize));
    if (static_cast<double>(width) * height > 268435456.0)
        throw Error("frame size " + std::to_string(width) + "x" + std::to_string(height) + " is too large");
    samples = std::clamp(samples, 1, std::max(1, maxSamples));
    if (width == m.width && height == m.height && samples == m.samples && m.msaaFbo.id()) return;
    m.width = width;
    m.height = height;
    m.samples = samples;
    auto makeRenderbuffer = [&](GLenum format) {
        GLuint id = 0;
        glCreateRenderbuffers(1, &id);
        glNamedRenderbufferStorageMultisample(id, samples > 1 ? samples : 0, format, width, height);
        return gpu::Renderbuffer(id);
    };
    m.msaaColor = makeRenderbuffer(GL_RGBA16F);
    m.msaaDepth = makeRenderbuffer(GL_DEPTH_COMPONENT24);
    m.msaaFbo = gpu::createFramebuffer();
    glNamedFramebufferRenderbuffer(m.msaaFbo.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.msaaColor.id());
    glNamedFramebufferRenderbuffer(m.msaaFbo.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.msaaDepth.id());
    gpu::checkFramebuffer(m.msaaFbo.id(), "multisampled HDR");
    auto makeTarget = [&](GLenum format, gpu::Texture& tex, gpu::Framebuffer& fbo, const char* name) {
        tex = gpu::createTexture(GL_TEXTURE_2D);
        glTextureStorage2D(tex.id(), 1, format, width, height);
        glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        fbo = gpu::createFramebuffer();
        glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, tex.id(), 0);
        gpu::checkFramebuffer(fbo.id(), name);
    };
    makeTarget(GL_RGBA16F, m.resolveTex, m.resolveFbo, "resolved HDR");
    // One-sample depth for the depth pass.
    GLuint depthId = 0;
    glCreateRenderbuffers(1, &depthId);
    glNamedRenderbufferStorage(depthId, GL_DEPTH_COMPONENT24, width, height);
    m.depthResolved = gpu::Renderbuffer(depthId);
    m.depthFbo = gpu::createFramebuffer();
    glNamedFramebufferRenderbuffer(m.depthFbo.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                   m.depthResolved.id());
    glNamedFramebufferDrawBuffer(m.depthFbo.id(), GL_NONE);
    glNamedFramebufferReadBuffer(m.depthFbo.id(), GL_NONE);
    gpu::checkFramebuffer(m.depthFbo.id(), "resolved depth");
    makeTarget(GL_RGBA8, m.displayTex, m.displayFbo, "display");
    gpu::checkGlError("Renderer::resize");
}

void Renderer::setEnvironment(const envmap::EnvMap& envIn, const EnvironmentSettings& settings) {
    Impl& m = *mImpl;
    m.envSettings = settings;
    m.env = toLatLong(envIn);
    // The lights leave the probe: SH projection and prefiltered cube read the residual.
    sh::LightExtraction extraction = sh::extractLights(m.env, settings.lights);
    m.lights = std::move(extraction.lights);
    m.residual = m.lights.empty() ? m.env : std::move(extraction.residual);
    uploadEnvironment(m.env, m.envTex);
    m.shadowsDirty = true;
    if (m.lights.empty())
        m.residualTex.reset();
    else
        uploadEnvironment(m.residual, m.residualTex);

    // Prefiltered specular cube, remapped texel for texel from arlight's faces to GL's.
    m.cube = envmap::prefilterGgx(m.residual, settings.specularSize, settings.specularLevels,
                                  settings.specularSamples);
    const int levels = static_cast<int>(m.cube.levels.size());
    m.cubeTex = gpu::createTexture(GL_TEXTURE_CUBE_MAP);
    glTextureStorage2D(m.cubeTex.id(), levels, GL_RGBA16F, settings.specularSize, settings.specularSize);
    for (int level = 0; level < levels; ++level) {
        const envmap::CubeLevel& faces = m.cube.levels[static_cast<std::size_t>(level)];
        const int n = faces[0].width();
        std::vector<glm::vec4> texels(static_cast<std::size_t>(n * n));
        for (int face = 0; face < 6; ++face) {
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec3 d =
                        glCubeDirection(face, (static_cast<float>(x) + 0.5f) / static_cast<float>(n),
                                        (static_cast<float>(y) + 0.5f) / static_cast<float>(n));
                    float s, t;
                    const envmap::CubeFace f = envmap::directionToCubeFace(glm::normalize(d), s, t);
                    const int sx = std::min(static_cast<int>(s * static_cast<float>(n)), n - 1),
                              sy = std::min(static_cast<int>(t * static_cast<float>(n)), n - 1);
                    texels[static_cast<std::size_t>(y * n + x)] =
                        glm::vec4(faces[static_cast<std::size_t>(f)].at(sx, sy), 1.0f);
                }
            glTextureSubImage3D(m.cubeTex.id(), level, 0, 0, face, n, n, 1, GL_RGBA, GL_FLOAT, texels.data());
        }
    }
    glTextureParameteri(m.cubeTex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(m.cubeTex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(m.cubeTex.id(), GL_TEXTURE_MAX_LEVEL, levels - 1);
    m.cubeSize = settings.specularSize;
    m.cubeLevels = levels;
    gpu::checkGlError("Renderer::setEnvironment");
}

void Renderer::updateEnvironment(const envmap::EnvMap& envIn) {
    Impl& m = *mImpl;
    if (!m.envTex.id())
        throw Error("Renderer: updateEnvironment needs a setEnvironment first (it sets the settings)");
    m.env = toLatLong(envIn);
    if (m.envSettings.lights.maxLights > 0) {
        sh::LightExtraction extraction = sh::extractLights(m.env, m.envSettings.lights);
        m.lights = std::move(extraction.lights);
        m.residual = m.lights.empty() ? m.env : std::move(extraction.residual);
    } else {
        m.lights.clear();
        m.residual = m.env;
    }
    uploadEnvironment(m.env, m.envTex);
    if (m.lights.empty())
        m.residualTex.reset();
    else
        uploadEnvironment(m.residual, m.residualTex);
    m.prefilterOnGpu();
    m.cube.levels.clear();  // the CPU copy no longer describes the GPU cube
    m.shadowsDirty = true;
    gpu::checkGlError("Renderer::updateEnvironment");
}

void Renderer::Impl::prefilterOnGpu() {
    const int size = envSettings.specularSize;
    const int maxLevels = 1 + static_cast<int>(std::log2(size));
    const int levels = std::clamp(envSettings.specularLevels, 1, maxLevels);
    if (!sourceCube.id() || sourceCubeSize != size) {
        sourceCube = gpu::createTexture(GL_TEXTURE_CUBE_MAP);
        glTextureStorage2D(sourceCube.id(), maxLevels, GL_RGBA16F, size, size);
        glTextureParameteri(sourceCube.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTextureParameteri(sourceCube.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        sourceCubeSize = size;
    }
    if (!cubeTex.id() || cubeSize != size || cubeLevels != levels) {
        cubeTex = gpu::createTexture(GL_TEXTURE_CUBE_MAP);
        glTextureStorage2D(cubeTex.id(), levels, GL_RGBA16F, size, size);
        glTextureParameteri(cubeTex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTextureParameteri(cubeTex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(cubeTex.id(), GL_TEXTURE_MAX_LEVEL, levels - 1);
        cubeSize = size;
        cubeLevels = levels;
    }
    // Level 0: the residual resampled into the faces (k x k samples per texel, as envmap::toCubeFaces),
    // then its mip chain.
    const double texelsPerFaceTexel =
        static_cast<double>(residual.width()) * residual.height() / (6.0 * size * size);
    const int k = std::clamp(static_cast<int>(std::ceil(std::sqrt(texelsPerFaceTexel) * 1.5)), 1, 8);
    const GLuint base = prefilterBase.id();
    glUseProgram(base);
    setUniform(base, "uSize", size);
    setUniform(base, "uK", k);
    glBindTextureUnit(shader::UNIT_ENV, residualTex.id() ? residualTex.id() : envTex.id());
    glBindImageTexture(0, sourceCube.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
    const GLuint groups = static_cast<GLuint>((size + 7) / 8);
    glDispatchCompute(groups, groups, 6);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                    GL_TEXTURE_UPDATE_BARRIER_BIT);
    const GLuint mip = prefilterMip.id();
    glUseProgram(mip);
    for (int level = 1; level < maxLevels; ++level) {
        const int n = std::max(1, size >> level);
        setUniform(mip, "uSize", n);
        glBindImageTexture(1, sourceCube.id(), level - 1, GL_TRUE, 0, GL_READ_ONLY, GL_RGBA16F);
        glBindImageTexture(0, sourceCube.id(), level, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
        const GLuint g = static_cast<GLuint>((n + 7) / 8);
        glDispatchCompute(g, g, 6);
        glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT);
    }
    glCopyImageSubData(sourceCube.id(), GL_TEXTURE_CUBE_MAP, 0, 0, 0, 0, cubeTex.id(), GL_TEXTURE_CUBE_MAP, 0,
                       0, 0, 0, size, size, 6);
    // Levels 1 ..: GGX lobes read from the source's mip chain.
    const GLuint ggx = prefilterGgx.id();
    glUseProgram(ggx);
    glBindTextureUnit(0, sourceCube.id());
    setUniform(ggx, "uSamples", std::max(1, envSettings.specularSamples));
    setUniform(ggx, "uBaseTexelSolidAngle",
               static_cast<float>(4.0 * 3.14159265358979323846 / (6.0 * size * size)));
    setUniform(ggx, "uMaxLod", static_cast<float>(maxLevels - 1));
    for (int level = 1; level < levels; ++level) {
        const float roughness = static_cast<float>(level) / static_cast<float>(levels - 1);
        const int n = std::max(1, size >> level);
        setUniform(ggx, "uSize", n);
        setUniform(ggx, "uAlpha", std::max(roughness * roughness, 1e-4f));
        glBindImageTexture(0, cubeTex.id(), level, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA16F);
        const GLuint g = static_cast<GLuint>((n + 7) / 8);
        glDispatchCompute(g, g, 6);
    }
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

envmap::PrefilteredCube Renderer::readPrefiltered() const {
    const Impl& m = *mImpl;
    envmap::PrefilteredCube out;
    for (int level = 0; level < m.cubeLevels; ++level) {
        const int n = std::max(1, m.cubeSize >> level);
        std::vector<glm::vec4> gl(static_cast<std::size_t>(n) * n * 6);
        glGetTextureImage(m.cubeTex.id(), level, GL_RGBA, GL_FLOAT,
                          static_cast<GLsizei>(gl.size() * sizeof(glm::vec4)), gl.data());
        envmap::CubeLevel faces;
        for (int f = 0; f < 6; ++f) {
            ImageRGB img(n, n);
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    // The same texel of GL's face layout: the uploads' remapping, inverted.
                    const glm::vec3 d =
                        envmap::cubeFaceDirection(static_cast<envmap::CubeFace>(f),
                                                  (static_cast<float>(x) + 0.5f) / static_cast<float>(n),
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

void Renderer::Impl::uploadVertices(std::span<const glm::vec3> positions,
                                    std::span<const glm::vec3> normals) {
    std::vector<float> interleaved;
    interleaved.reserve(positions.size() * 8);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const glm::vec3 p = positions[i], n = normals[i];
        const glm::vec2 uv = uvs[i];
        interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
    }
    // Same size (a deforming mesh): update in place, so the vertex array keeps its binding.
    const std::size_t bytes = std::max<std::size_t>(interleaved.size(), 1) * sizeof(float);
    GLint size = 0;
    if (vertices.id()) glGetNamedBufferParameteriv(vertices.id(), GL_BUFFER_SIZE, &size);
    if (vertices.id() && static_cast<std::size_t>(size) == bytes && !interleaved.empty())
        glNamedBufferSubData(vertices.id(), 0, static_cast<GLsizeiptr>(bytes), interleaved.data());
    else
        vertices = gpu::createBuffer(bytes, interleaved.empty() ? nullptr : interleaved.data());
}

void Renderer::Impl::updateBounds(std::span<const glm::vec3> world) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : world) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    boundsCentre = world.empty() ? glm::vec3(0.0f) : 0.5f * (lo + hi);
    boundsRadius = 0.0f;
    for (const glm::vec3& p : world) boundsRadius = std::max(boundsRadius, glm::length(p - boundsCentre));
}

void Renderer::setMesh(const io::Mesh& mesh, const glm::mat4& model) {
    Impl& m = *mImpl;
    m.model = model;
    m.uvs = mesh.uvs;
    m.uvs.resize(mesh.positions.size(), glm::vec2(0.0f));
    m.meshIndices = mesh.indices;
    m.vertices.reset();
    m.uploadVertices(mesh.positions, mesh.normals);
    m.indices = gpu::createBuffer(std::max<std::size_t>(mesh.indices.size(), 1) * sizeof(std::uint32_t),
                                  mesh.indices.empty() ? nullptr : mesh.indices.data());
    m.meshVao = meshVertexArray(m.vertices.id(), m.indices.id());  // accessibility bound by computeAo
    std::vector<glm::vec3> world(mesh.positions.size());
    for (std::size_t i = 0; i < world.size(); ++i)
        world[i] = glm::vec3(model * glm::vec4(mesh.positions[i], 1.0f));
    m.updateBounds(world);
    m.shadowsDirty = true;
    m.surfels.emplace(world, mesh.indices);
    m.cpuAo.invalidateTopology();
    if (m.gpuAo) m.gpuAo->invalidateTopology();
    m.aoDirty = true;
    m.primitives = mesh.primitives;
    m.materials.clear();
    for (const io::Material& src : mesh.materials) {
        GpuMaterial g;
        g.baseColor = src.baseColor;
        g.metallic = src.metallic;
        g.roughness = src.roughness;
        if (src.baseColorTexture) g.baseColorTex = uploadTexture2D(*src.baseColorTexture, true);
        if (src.metallicRoughnessTexture)
            g.metalRoughTex = uploadTexture2D(*src.metallicRoughnessTexture, true);
        m.materials.push_back(std::move(g));
    }
    gpu::checkGlError("Renderer::setMesh");
}

void Renderer::updateMeshVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
    Impl& m = *mImpl;
    if (!m.surfels || positions.size() != m.uvs.size() || normals.size() != positions.size())
        throw Error("Renderer: updateMeshVertices needs the vertex count of the mesh given to setMesh (" +
                    std::to_string(m.uvs.size()) + "), got " + std::to_string(positions.size()));
    m.uploadVertices(positions, normals);
    std::vector<glm::vec3> world(positions.size());
    for (std::size_t i = 0; i < world.size(); ++i)
        world[i] = glm::vec3(m.model * glm::vec4(positions[i], 1.0f));
    m.updateBounds(world);
    m.shadowsDirty = true;
    m.surfels->update(world);
    m.aoDirty = true;
}

void Renderer::setAmbientOcclusion(const AoOptions& options) {
    Impl& m = *mImpl;
    ao::validate(options.settings);
    m.aoOptions = options;
    m.aoDirty = true;
}

AoDevice parseAoDevice(const std::string& t) {
    if (t == "auto") return AoDevice::Auto;
    if (t == "gpu") return AoDevice::Gpu;
    if (t == "cpu") return AoDevice::Cpu;
    throw Error("unknown AO device '" + t + "' (expected auto, gpu or cpu)");
}

bool Renderer::aoOnGpu() const {
    const AoDevice d = mImpl->aoOptions.device;
    if (d != AoDevice::Auto) return d == AoDevice::Gpu;
    static const bool software = [] {
        const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        const std::string name = r ? r : "";
        return name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos ||
               name.find("SwiftShader") != std::string::npos;
    }();
    return !software;
}

void Renderer::computeAo() {
    Impl& m = *mImpl;
    if (!m.aoDirty || !m.surfels || !m.meshVao.id()) {
        m.computeGroundAo();  // a ground set after the object's AO
        return;
    }
    const GLuint vao = m.meshVao.id();
    m.timer.begin("ambient occlusion");
    if (!m.aoOptions.enabled) {
        glDisableVertexArrayAttrib(vao, 3);
    } else if (aoOnGpu()) {
        if (!m.gpuAo) m.gpuAo = std::make_unique<ao::GpuOcclusion>();
        m.gpuAo->setSettings(m.aoOptions.settings);
        m.gpuAo->compute(*m.surfels);
        glVertexArrayVertexBuffer(vao, 1, m.gpuAo->vertexBuffer(), 0, sizeof(float));
        glEnableVertexArrayAttrib(vao, 3);
    } else {
        m.cpuAo.setSettings(m.aoOptions.settings);
        m.cpuAoValues = m.surfels->toVertices(m.cpuAo.compute(*m.surfels));
        const std::size_t bytes = std::max<std::size_t>(m.cpuAoValues.size(), 1) * sizeof(float);
        m.cpuAoBuffer = gpu::createBuffer(bytes, m.cpuAoValues.empty() ? nullptr : m.cpuAoValues.data());
        glVertexArrayVertexBuffer(vao, 1, m.cpuAoBuffer.id(), 0, sizeof(float));
        glEnableVertexArrayAttrib(vao, 3);
    }
    m.groundAoDirty = true;
    m.computeGroundAo();
    m.timer.end("ambient occlusion");
    m.aoDirty = false;
    gpu::checkGlError("Renderer::computeAo");
}

std::vector<float> Renderer::readAo() const {
    const Impl& m = *mImpl;
    const std::size_t n = m.uvs.size();
    if (!m.aoOptions.enabled || !m.surfels) return std::vector<float>(n, 1.0f);
    if (!aoOnGpu()) return m.cpuAoValues;
    std::vector<float> out(n);
    if (n)
        glGetNamedBufferSubData(m.gpuAo->vertexBuffer(), 0, static_cast<GLsizeiptr>(n * sizeof(float)),
                                out.data());
    return out;
}

void Renderer::setPost(std::optional<post::PostSettings> settings, float brighten, float darken) {
    Impl& m = *mImpl;
    m.postSettings = std::move(settings);
    if (m.postSettings) {
        if (!m.gpuPost) m.gpuPost = std::make_unique<post::GpuPost>();
        m.gpuPost->setAdaptation(brighten, darken);
    }
    m.postDone = false;
}

void Renderer::applyPost(float dt) {
    Impl& m = *mImpl;
    m.postDone = false;
    if (!m.postSettings) return;
    m.timer.begin("post chain");
    // The resolved frame is bottom-up: the glare's vertical direction is flipped to match the picture.
    m.gpuPost->process(m.resolveTex.id(), m.width, m.height, *m.postSettings, dt, true);
    m.timer.end("post chain");
    m.postDone = true;
}

post::Exposure Renderer::postExposure() const {
    return mImpl->gpuPost ? mImpl->gpuPost->readExposure() : post::Exposure{};
}

ImageRGBA Renderer::readPostLinear() const {
    const Impl& m = *mImpl;
    if (!m.postDone) throw Error("Renderer: no post result (setPost, then render or applyPost)");
    const ImageRGBA raw = m.gpuPost->readResult();
    ImageRGBA img(raw.width(), raw.height());
    for (int y = 0; y < raw.height(); ++y)
        for (int x = 0; x < raw.width(); ++x) img.at(x, y) = raw.at(x, raw.height() - 1 - y);
    return img;
}

void Renderer::setMaterialOverride(std::optional<MaterialOverride> o) {
    mImpl->override_ = o;
}

void validate(const ShadowSettings& s) {
    auto check = [](int value, int lo, int hi, const char* name) {
        if (value < lo || value > hi)
            throw Error(std::string("shadow setting '") + name + "' must be between " + std::to_string(lo) +
                        " and " + std::to_string(hi) + " (got " + std::to_string(value) + ")");
    };
    check(s.lights, 0, kMaxShadowedLights, "lights");
    check(s.mapSize, 256, 8192, "mapSize");
    check(s.blockerSamples, 1, 64, "blockerSamples");
    check(s.filterSamples, 1, 64, "filterSamples");
}

void Renderer::setShadows(const ShadowSettings& settings) {
    validate(settings);
    mImpl->shadowSettings = settings;
    mImpl->shadowsDirty = true;
}

void Renderer::Impl::computeGroundAo() {
    if (!ground || !groundAoDirty) return;
    groundAoDirty = false;
    if (!aoOptions.enabled || !surfels || surfels->empty()) {
        groundAo.assign(groundLocal.size(), 1.0f);
    } else {
        // Rays from the grid vertices against the object (cosine-weighted, 256 each: a ray is 0.4%), for
        // the vertices within 10 bounding radii of the object's centre; beyond, a sphere of that radius
        // hides at most (1/10)^3 = 0.1% of the sky, and they keep 1.
        const glm::mat4 toWorld = groundModel();
        std::vector<glm::vec3> points;
        std::vector<std::size_t> which;
        for (std::size_t i = 0; i < groundLocal.size(); ++i) {
            const glm::vec3 p = glm::vec3(toWorld * glm::vec4(groundLocal[i], 1.0f));
            if (glm::length(p - boundsCentre) > 10.0f * boundsRadius) continue;
            points.push_back(p);
            which.push_back(i);
        }
        ao::RayTraceSettings st;
        st.rays = 256;
        std::vector<glm::vec3> normals;
        for (std::size_t i : which) normals.push_back(groundNormals[i]);
        const std::vector<float> near =
            ao::rayTracedAccessibilityAt(*surfels, points, normals, st).accessibility;
        groundAo.assign(groundLocal.size(), 1.0f);
        for (std::size_t k = 0; k < which.size(); ++k) groundAo[which[k]] = near[k];
    }
    glNamedBufferSubData(groundAoBuffer.id(), 0, static_cast<GLsizeiptr>(groundAo.size() * sizeof(float)),
                         groundAo.data());
}

std::vector<float> Renderer::readGroundAo() const {
    return mImpl->ground ? mImpl->groundAo : std::vector<float>{};
}

void Renderer::setPlate(std::optional<ImageRGBA> plate) {
    Impl& m = *mImpl;
    if (!plate) {
        m.plateTex.reset();
        m.plateWidth = m.plateHeight = 0;
        return;
    }
    setPlate(*plate);
}

void Renderer::setPlate(const ImageRGBA& plate) {
    Impl& m = *mImpl;
    if (plate.width() < 1 || plate.height() < 1) throw Error("Renderer: the background plate is empty");
    if (!m.plateTex.id() || m.plateWidth != plate.width() || m.plateHeight != plate.height()) {
        m.plateTex = gpu::createTexture(GL_TEXTURE_2D);
        glTextureStorage2D(m.plateTex.id(), 1, GL_RGBA32F, plate.width(), plate.height());
    }
    glTextureSubImage2D(m.plateTex.id(), 0, 0, 0, plate.width(), plate.height(), GL_RGBA, GL_FLOAT,
                        plate.data());
    m.plateWidth = plate.width();
    m.plateHeight = plate.height();
    gpu::checkGlError("Renderer::setPlate");
}

void Renderer::setEnvironmentRotation(float radians) {
    if (!std::isfinite(radians)) throw Error("the environment's rotation must be finite");
    mImpl->envSettings.rotation = radians;
    mImpl->shadowsDirty = true;  // the lights turn with the probe
}

void Renderer::setEnvironmentIntensity(float intensity) {
    if (!(intensity > 0.0f) || !std::isfinite(intensity))
        throw Error("the environment's intensity must be a finite number > 0");
    mImpl->envSettings.intensity = intensity;
}

void Renderer::setGround(std::optional<GroundPlane> ground) {
    Impl& m = *mImpl;
    if (ground && !ground->proxy &&
        !(ground->size > 0.0f && std::isfinite(ground->size) && std::isfinite(ground->height)))
        throw Error("the ground needs a finite size > 0 and a finite height");
    if (ground && ground->proxy &&
        (ground->proxy->indices.empty() || ground->proxy->normals.size() != ground->proxy->positions.size()))
        throw Error("the ground's proxy mesh needs triangles and a normal per vertex");
    m.ground = ground;
    m.shadowsDirty = true;
    if (!ground) return;
    const io::Mesh plane = ground->proxy ? *ground->proxy : io::planeGrid(ground->size, kGroundGrid);
    m.groundLocal = plane.positions;
    m.groundNormals.clear();
    for (const glm::vec3& n : plane.normals)
        m.groundNormals.push_back(glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0.0f, 1.0f, 0.0f));
    m.groundAo.assign(plane.positions.size(), 1.0f);
    m.groundAoDirty = true;
    std::vector<float> interleaved;
    for (std::size_t i = 0; i < plane.positions.size(); ++i) {
        const glm::vec3 p = plane.positions[i], n = plane.normals[i];
        const glm::vec2 uv = i < plane.uvs.size() ? plane.uvs[i] : glm::vec2(0.0f);
        interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
    }
    m.groundVertices = gpu::createBuffer(interleaved.size() * sizeof(float), interleaved.data());
    m.groundIndices = gpu::createBuffer(plane.indices.size() * sizeof(std::uint32_t), plane.indices.data());
    m.groundIndexCount = static_cast<GLsizei>(plane.indices.size());
    m.groundVao = meshVertexArray(m.groundVertices.id(), m.groundIndices.id());
    // Attribute 3: the ground's accessibility (computeAo).
    m.groundAoBuffer =
        gpu::createBuffer(m.groundAo.size() * sizeof(float), m.groundAo.data(), GL_DYNAMIC_STORAGE_BIT);
    glVertexArrayVertexBuffer(m.groundVao.id(), 1, m.groundAoBuffer.id(), 0, sizeof(float));
    glEnableVertexArrayAttrib(m.groundVao.id(), 3);
    gpu::checkGlError("Renderer::setGround");
}

int Renderer::shadowedLightCount() const {
    const Impl& m = *mImpl;
    if (!m.meshVao.id() || m.boundsRadius <= 0.0f) return 0;
    return static_cast<int>(
        std::min({m.lights.size(), MAX_SHADER_LIGHTS, static_cast<std::size_t>(m.shadowSettings.lights)}));
}

void Renderer::Impl::renderShadowMaps(const glm::mat3& toEnv) {
    if (!shadowsDirty) return;
    shadowsDirty = false;
    shadowViews.clear();
    const int count = static_cast<int>(
        std::min({lights.size(), MAX_SHADER_LIGHTS, static_cast<std::size_t>(shadowSettings.lights)}));
    if (count == 0 || !meshVao.id() || boundsRadius <= 0.0f) return;
    const int size = shadowSettings.mapSize;
    if (!shadowTex.id() || shadowTexSize != size) {
        shadowTex = gpu::createTexture(GL_TEXTURE_2D_ARRAY);
        glTextureStorage3D(shadowTex.id(), 1, GL_DEPTH_COMPONENT32F, size, size, kMaxShadowedLights);
        shadowFbos.clear();
        for (int layer = 0; layer < kMaxShadowedLights; ++layer) {
            gpu::Framebuffer fbo = gpu::createFramebuffer();
            glNamedFramebufferTextureLayer(fbo.id(), GL_DEPTH_ATTACHMENT, shadowTex.id(), 0, layer);
            glNamedFramebufferDrawBuffer(fbo.id(), GL_NONE);
            gpu::checkFramebuffer(fbo.id(), "shadow map");
            shadowFbos.push_back(std::move(fbo));
        }
        shadowTexSize = size;
    }
    // The casters: the object, and the ground when set (it hides lights from below its plane).
    float sceneRadius = boundsRadius;
    glm::mat4 groundMatrix(1.0f);
    if (ground) {
        groundMatrix = groundModel();
        if (ground->proxy) {
            for (const glm::vec3& q : groundLocal)
                sceneRadius = std::max(sceneRadius, glm::length(q - boundsCentre));
        } else {
            sceneRadius = std::max(sceneRadius,
                                   std::hypot(boundsCentre.y - ground->height, ground->size * 0.70710678f));
        }
    }
    const glm::mat3 toWorld = glm::transpose(toEnv);
    const GLuint p = shadowDepth.id();
    glUseProgram(p);
    glViewport(0, 0, size, size);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glEnable(GL_DEPTH_CLAMP);  // casters in front of the near plane still cast
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 2.0f);
    for (int i = 0; i < count; ++i) {
        const sh::Light& light = lights[static_cast<std::size_t>(i)];
        shadowViews.push_back(fitShadowView(glm::normalize(toWorld * light.direction), light.halfAngle(),
                                            boundsCentre, boundsRadius, sceneRadius, size));
        glBindFramebuffer(GL_FRAMEBUFFER, shadowFbos[static_cast<std::size_t>(i)].id());
        glClearDepth(1.0);
        glClear(GL_DEPTH_BUFFER_BIT);
        setUniform(p, "uLightViewProj", shadowViews.back().viewProj);
        setUniform(p, "uModel", model);
        glBindVertexArray(meshVao.id());
        for (const io::Primitive& prim : primitives)
            glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(prim.indexCount), GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(static_cast<std::uintptr_t>(prim.firstIndex) *
                                                         sizeof(std::uint32_t)));
        if (ground) {
            setUniform(p, "uModel", groundMatrix);
            glBindVertexArray(groundVao.id());
            glDrawElements(GL_TRIANGLES, groundIndexCount, GL_UNSIGNED_INT, nullptr);
        }
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_DEPTH_CLAMP);

    gpu::checkGlError("Renderer: shadow maps");
}

void Renderer::setShProjection(ShMethod method, int uniformN, glm::vec3 windowFactors) {
    if (uniformN < 1) throw Error("SH uniform sampling needs N >= 1");
    mImpl->method = method;
    mImpl->uniformN = uniformN;
    mImpl->window = windowFactors;
}

void Renderer::setShSmoothing(float timeConstant) {
    if (!(timeConstant >= 0.0f) || !std::isfinite(timeConstant))
        throw Error("SH smoothing: the time constant must be a finite number of seconds >= 0");
    mImpl->shTimeConstant = timeConstant;
}

void Renderer::projectSh(float dt) {
    Impl& m = *mImpl;
    if (!m.envTex.id()) throw Error("Renderer: no environment set");
    const bool uniform = m.method == ShMethod::Uniform;
    m.timer.begin("sh projection");
    const GLuint p = uniform ? m.shUniform.id() : m.shExact.id();
    const int count = uniform ? m.uniformN * m.uniformN : m.residual.width() * m.residual.height();
    // Enough groups to fill the GPU, few enough for a cheap second pass.
    m.projectionGroups = std::clamp((count + 1023) / 1024, 1, kMaxProjectionGroups);
    glUseProgram(p);
    setUniform(p, "uCount", count);
    setUniform(p, "uN", uniform ? m.uniformN : m.residual.width());
    glBindTextureUnit(shader::UNIT_ENV, m.residualTex.id() ? m.residualTex.id() : m.envTex.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, shader::SSBO_PARTIALS, m.partials.id());
    glDispatchCompute(static_cast<GLuint>(m.projectionGroups), 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    const GLuint r = m.shReduce.id();
    glUseProgram(r);
    setUniform(r, "uGroups", m.projectionGroups);
    const float w[3] = {m.window.x, m.window.y, m.window.z};
    glProgramUniform1fv(r, glGetUniformLocation(r, "uWindow"), 3, w);
    // First projection, no elapsed time, or no smoothing: the new coefficients as they are.
    const bool smooth = m.shTimeConstant > 0.0f && dt >= 0.0f && m.shProjected;
    setUniform(r, "uBlend", smooth ? 1.0f - std::exp(-dt / m.shTimeConstant) : 1.0f);
    m.shProjected = true;
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, shader::SSBO_COEFFS, m.coeffs.id());
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    m.timer.end("sh projection");
}

void Renderer::drawFrame(const Camera& camera) {
    Impl& m = *mImpl;
    m.postDone = false;
    if (!m.msaaFbo.id()) throw Error("Renderer: resize() was not called");
    const float aspect = static_cast<float>(m.width) / static_cast<float>(m.height);
    const glm::mat4 viewProj = camera.projection(aspect) * camera.view();
    // rotateY(d, -rotation) as a matrix: the environment direction of a world direction.
    const float c = std::cos(-m.envSettings.rotation), sn = std::sin(-m.envSettings.rotation);
    const glm::mat3 toEnv(glm::vec3(c, 0.0f, -sn), glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(sn, 0.0f, c));

    // Shadow maps.
    m.timer.begin("shadow maps");
    m.renderShadowMaps(toEnv);
    m.timer.end("shadow maps");

    glBindFramebuffer(GL_FRAMEBUFFER, m.msaaFbo.id());
    glViewport(0, 0, m.width, m.height);
    // The shadow pass multiplies white; the object pass draws over nothing.
    const float clear = m.pass == Impl::Pass::Shadow ? 1.0f : 0.0f;
    glClearColor(clear, clear, clear, clear);
    glClearDepth(1.0);
    glDepthMask(GL_TRUE);  // glClear honours the depth mask, which the background pass leaves off
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    // Background.
    m.timer.begin("background");
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    if (m.plateTex.id() && (m.plateWidth != m.width || m.plateHeight != m.height))
        throw Error("Renderer: the frame is " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                    " but the background plate is " + std::to_string(m.plateWidth) + "x" +
                    std::to_string(m.plateHeight));
    const GLuint bg = m.plateTex.id() ? m.backgroundPlate.id() : m.background.id();
    glUseProgram(bg);
    setUniform(bg, "uInvViewProj", glm::inverse(viewProj));
    setUniform(bg, "uToEnv", toEnv);
    setUniform(bg, "uCameraPos", camera.position);
    setUniform(bg, "uIntensity", m.envSettings.intensity);
    glBindTextureUnit(shader::UNIT_ENV, m.envTex.id());
    glBindTextureUnit(shader::UNIT_PLATE, m.plateTex.id());
    glBindVertexArray(m.emptyVao.id());
    if (m.pass == Impl::Pass::Composite) glDrawArrays(GL_TRIANGLES, 0, 3);
    m.timer.end("background");

    // Object, then the ground.
    m.timer.begin("object and ground");
    if (m.meshVao.id()) {
        glEnable(GL_DEPTH_TEST);
        glDepthMask(GL_TRUE);
        glDepthFunc(GL_LESS);
        // The frame's uniforms, for the mesh program and the shadow catcher's.
        const auto setFrameUniforms = [&](GLuint p) {
            setUniform(p, "uViewProj", viewProj);
            setUniform(p, "uCameraPos", camera.position);
            setUniform(p, "uMaxLod", static_cast<float>(m.cube.levels.size() - 1));
            setUniform(p, "uToEnv", toEnv);
            setUniform(p, "uIntensity", m.envSettings.intensity);
            const int lightCount =
                static_cast<int>(std::min<std::size_t>(m.lights.size(), MAX_SHADER_LIGHTS));
            setUniform(p, "uLightCount", lightCount);
            if (lightCount > 0) {
                std::vector<glm::vec4> dirs;
                std::vector<glm::vec3> powers;
                for (int i = 0; i < lightCount; ++i) {
                    const sh::Light& l = m.lights[static_cast<std::size_t>(i)];
                    dirs.emplace_back(l.direction, static_cast<float>(l.solidAngle));
                    powers.emplace_back(l.power);
                }
                glProgramUniform4fv(p, glGetUniformLocation(p, "uLightDir"), lightCount,
                                    glm::value_ptr(dirs[0]));
                glProgramUniform3fv(p, glGetUniformLocation(p, "uLightPower"), lightCount,
                                    glm::value_ptr(powers[0]));
            }
            const int shadowCount = static_cast<int>(m.shadowViews.size());
            setUniform(p, "uShadowCount", shadowCount);
            if (shadowCount > 0) {
                std::vector<glm::mat4> toMap;
                std::vector<glm::mat3> rotation;
                std::vector<glm::vec4> params;
                for (const ShadowView& v : m.shadowViews) {
                    toMap.push_back(v.toMap);
                    rotation.push_back(v.rotation);
                    params.emplace_back(v.extent, v.range, v.tanHalfAngle, v.texel);
                }
                glProgramUniformMatrix4fv(p, glGetUniformLocation(p, "uShadowMatrix"), shadowCount, GL_FALSE,
                                          glm::value_ptr(toMap[0]));
                glProgramUniformMatrix3fv(p, glGetUniformLocation(p, "uShadowRotation"), shadowCount,
                                          GL_FALSE, glm::value_ptr(rotation[0]));
                glProgramUniform4fv(p, glGetUniformLocation(p, "uShadowParams"), shadowCount,
                                    glm::value_ptr(params[0]));
                setUniform(p, "uBlockerSamples", m.shadowSettings.blockerSamples);
                setUniform(p, "uFilterSamples", m.shadowSettings.filterSamples);
                auto vogel = [](int n) {
                    std::vector<glm::vec2> disc;
                    for (int k = 0; k < n; ++k) {
                        const float r = std::sqrt((static_cast<float>(k) + 0.5f) / static_cast<float>(n)),
                                    a = static_cast<float>(k) * 2.39996323f;
                        disc.emplace_back(r * std::cos(a), r * std::sin(a));
                    }
                    return disc;
                };
                const std::vector<glm::vec2> blockerDisc = vogel(m.shadowSettings.blockerSamples),
                                             filterDisc = vogel(m.shadowSettings.filterSamples);
                glProgramUniform2fv(p, glGetUniformLocation(p, "uBlockerDisc"),
                                    static_cast<GLsizei>(blockerDisc.size()), glm::value_ptr(blockerDisc[0]));
                glProgramUniform2fv(p, glGetUniformLocation(p, "uFilterDisc"),
                                    static_cast<GLsizei>(filterDisc.size()), glm::value_ptr(filterDisc[0]));
                glBindTextureUnit(shader::UNIT_SHADOW_DEPTH, m.shadowTex.id());
                glBindTextureUnit(shader::UNIT_SHADOW_COMPARE, m.shadowTex.id());
                glBindSampler(shader::UNIT_SHADOW_DEPTH, m.shadowDepthSampler.id());
                glBindSampler(shader::UNIT_SHADOW_COMPARE, m.shadowCompareSampler.id());
            }
        };
        const GLuint p = m.mesh.id();
        glUseProgram(p);
        setFrameUniforms(p);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, shader::SSBO_COEFFS, m.coeffs.id());
        glBindTextureUnit(shader::UNIT_PREFILTERED, m.cubeTex.id());
        glBindTextureUnit(shader::UNIT_DFG, m.dfgTex.id());
        auto setMaterial = [&](const MaterialOverride& mat) {
            setUniform(p, "uBaseColor", glm::vec4(mat.baseColor, 1.0f));
            setUniform(p, "uMetallic", mat.metallic);
            setUniform(p, "uRoughness", mat.roughness);
            setUniform(p, "uReflectance", mat.reflectance);
        };
        setUniform(p, "uModel", m.model);
        setUniform(p, "uNormalMatrix", glm::mat3(glm::inverseTranspose(glm::mat3(m.model))));
        glBindVertexArray(m.meshVao.id());
        glVertexAttrib1f(3, 1.0f);  // the accessibility when AO is off (attribute 3 disabled)
        if (m.pass == Impl::Pass::Shadow)
            glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);  // the object only hides the ground
        for (const io::Primitive& prim : m.primitives) {
            const GpuMaterial& mat = m.materials[static_cast<std::size_t>(prim.material)];
            setMaterial(m.override_
                            ? *m.override_
                            : MaterialOverride{glm::vec3(mat.baseColor), mat.metallic, mat.roughness, 0.5f});
            if (!m.override_) setUniform(p, "uBaseColor", mat.baseColor);
            const bool useTex = !m.override_;
            setUniform(p, "uHasBaseColorTex", static_cast<int>(useTex && mat.baseColorTex.id() != 0));
            setUniform(p, "uHasMetalRoughTex", static_cast<int>(useTex && mat.metalRoughTex.id() != 0));
            glBindTextureUnit(shader::UNIT_BASE_COLOR,
                              mat.baseColorTex.id() ? mat.baseColorTex.id() : m.whiteTex.id());
            glBindTextureUnit(shader::UNIT_METAL_ROUGH,
                              mat.metalRoughTex.id() ? mat.metalRoughTex.id() : m.whiteTex.id());
            glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(prim.indexCount), GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(static_cast<std::uintptr_t>(prim.firstIndex) *
                                                         sizeof(std::uint32_t)));
        }
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        // The catcher belongs to the shadow pass and the composite; a drawn ground to the object pass too.
        const bool drawGround =
            m.ground && (m.ground->catcher ? m.pass != Impl::Pass::Object : m.pass != Impl::Pass::Shadow);
        if (drawGround) {
            // The catcher has its own program (CATCHER: the shadow ratio only, no shading to pay for).
            const GLuint g = m.ground->catcher ? m.meshCatcher.id() : p;
            if (g != p) {
                glUseProgram(g);
                setFrameUniforms(g);
            }
            setUniform(g, "uModel", m.groundModel());
            setUniform(g, "uNormalMatrix", glm::mat3(1.0f));
            setUniform(g, "uBaseColor", glm::vec4(m.ground->material.baseColor, 1.0f));
            setUniform(g, "uMetallic", m.ground->material.metallic);
            setUniform(g, "uRoughness", m.ground->material.roughness);
            setUniform(g, "uReflectance", m.ground->material.reflectance);
            setUniform(g, "uHasBaseColorTex", 0);
            setUniform(g, "uHasMetalRoughTex", 0);
            glBindVertexArray(m.groundVao.id());
            if (m.ground->catcher) {
                // What is behind (the plate) times the share of light the object leaves the ground; the
                // object, drawn first, hides the ground by depth.
                glDepthMask(GL_FALSE);
                glEnable(GL_BLEND);
                glBlendFunc(GL_DST_COLOR, GL_ZERO);
            }
            glDrawElements(GL_TRIANGLES, m.groundIndexCount, GL_UNSIGNED_INT, nullptr);
            if (m.ground->catcher) {
                glDisable(GL_BLEND);
                glDepthMask(GL_TRUE);
            }
        }
        glBindSampler(shader::UNIT_SHADOW_DEPTH, 0);
        glBindSampler(shader::UNIT_SHADOW_COMPARE, 0);
    }
    m.timer.end("object and ground");
    m.timer.begin("msaa resolve");
    glBlitNamedFramebuffer(m.msaaFbo.id(), m.resolveFbo.id(), 0, 0, m.width, m.height, 0, 0, m.width,
                           m.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    m.timer.end("msaa resolve");
    gpu::checkGlError("Renderer::drawFrame");
}

ArPasses Renderer::renderPasses(const Camera& camera) {
    Impl& m = *mImpl;
    ArPasses out;
    const auto draw = [&](Impl::Pass pass) {
        m.pass = pass;
        try {
            drawFrame(camera);
        } catch (...) {
            m.pass = Impl::Pass::Composite;
            throw;
        }
        m.pass = Impl::Pass::Composite;
    };
    draw(Impl::Pass::Object);
    out.object = readHdr();
    // Depth: the object pass's depth buffer, one sample, as distance along the view axis.
    glBlitNamedFramebuffer(m.msaaFbo.id(), m.depthFbo.id(), 0, 0, m.width, m.height, 0, 0, m.width, m.height,
                           GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    std::vector<float> d(static_cast<std::size_t>(m.width) * m.height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.depthFbo.id());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, m.width, m.height, GL_DEPTH_COMPONENT, GL_FLOAT, d.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    out.depth = Image<float>(m.width, m.height);
    const double n = camera.nearPlane, f = camera.farPlane;
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            const double z = d[static_cast<std::size_t>(m.height - 1 - y) * m.width + x];
            out.depth.at(x, y) =
                z >= 1.0 ? 1e10f : static_cast<float>(2.0 * n * f / ((f + n) - (2.0 * z - 1.0) * (f - n)));
        }
    draw(Impl::Pass::Shadow);
    out.shadow = readHdr();
    draw(Impl::Pass::Composite);
    gpu::checkGlError("Renderer::renderPasses");
    return out;
}

void Renderer::render(const Camera& camera, float dt) {
    projectSh(dt);
    computeAo();
    drawFrame(camera);
    applyPost(dt);
}

ImageRGBA Renderer::readHdr() const {
    const Impl& m = *mImpl;
    ImageRGBA img(m.width, m.height);
    std::vector<glm::vec4> raw(img.size());
    glGetTextureImage(m.resolveTex.id(), 0, GL_RGBA, GL_FLOAT,
                      static_cast<GLsizei>(raw.size() * sizeof(glm::vec4)), raw.data());
    for (int y = 0; y < m.height; ++y)
        std::memcpy(&img.at(0, y), &raw[static_cast<std::size_t>((m.height - 1 - y) * m.width)],
                    sizeof(glm::vec4) * static_cast<std::size_t>(m.width));
    return img;
}

void Renderer::Impl::encodeDisplay(float exposureEv) {
    glBindFramebuffer(GL_FRAMEBUFFER, displayFbo.id());
    glViewport(0, 0, width, height);
    glDisable(GL_DEPTH_TEST);
    const GLuint p = display.id();
    glUseProgram(p);
    // The post chain's display-linear result, or the HDR frame times 2^exposure.
    setUniform(p, "uExposureScale", postDone ? 1.0f : std::exp2(exposureEv));
    glBindTextureUnit(0, postDone ? gpuPost->resultTexture() : resolveTex.id());
    glBindVertexArray(emptyVao.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

std::vector<unsigned char> Renderer::readDisplay(float exposureEv) {
    Impl& m = *mImpl;
    m.encodeDisplay(exposureEv);
    std::vector<unsigned char> raw(static_cast<std::size_t>(m.width) * m.height * 4), out(raw.size());
    glGetTextureImage(m.displayTex.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(raw.size()),
                      raw.data());
    const std::size_t row = static_cast<std::size_t>(m.width) * 4;
    for (int y = 0; y < m.height; ++y)
        std::memcpy(&out[static_cast<std::size_t>(y) * row],
                    &raw[static_cast<std::size_t>(m.height - 1 - y) * row], row);
    gpu::checkGlError("Renderer::readDisplay");
    return out;
}

void Renderer::presentTo(unsigned framebuffer, int x, int y, int width, int height, float exposureEv) {
    Impl& m = *mImpl;
    m.encodeDisplay(exposureEv);
    const GLenum filter = width == m.width && height == m.height ? GL_NEAREST : GL_LINEAR;
    glBlitNamedFramebuffer(m.displayFbo.id(), framebuffer, 0, 0, m.width, m.height, x, y, x + width,
                           y + height, GL_COLOR_BUFFER_BIT, filter);
    gpu::checkGlError("Renderer::presentTo");
}

void Renderer::readShCoefficients(sh::ShCoeffs& radiance, sh::ShCoeffs& irradiance) const {
    float raw[18 * 4];
    glGetNamedBufferSubData(mImpl->coeffs.id(), 0, sizeof raw, raw);
    for (int i = 0; i < 9; ++i) {
        radiance[static_cast<std::size_t>(i)] = glm::vec3(raw[4 * i], raw[4 * i + 1], raw[4 * i + 2]);
        irradiance[static_cast<std::size_t>(i)] =
            glm::vec3(raw[36 + 4 * i], raw[36 + 4 * i + 1], raw[36 + 4 * i + 2]);
    }
}

void Renderer::setTiming(bool on) {
    mImpl->timer.enable(on);
}

PassTimings Renderer::lastGpuTimings() const {
    return mImpl->timer.gpu();
}

PassTimings Renderer::lastTimings() const {
    return mImpl->timer.wall();
}

const envmap::EnvMap& Renderer::environment() const {
    return mImpl->env;
}
const envmap::EnvMap& Renderer::residual() const {
    return mImpl->residual;
}
const std::vector<sh::Light>& Renderer::lights() const {
    return mImpl->lights;
}
const envmap::PrefilteredCube& Renderer::prefiltered() const {
    return mImpl->cube;
}
const Image<glm::vec2>& Renderer::dfg() const {
    return mImpl->dfgTable;
}
int Renderer::width() const {
    return mImpl->width;
}
int Renderer::height() const {
    return mImpl->height;
}

}  // namespace arlight::render
