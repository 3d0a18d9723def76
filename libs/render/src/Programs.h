#pragma once
// The renderer's GPU programs, one typed class each: built once from the embedded shaders (with the
// constants of ShaderInterface.h injected), their uniform locations looked up once.

#include <string>
#include <vector>

#include "arlight/gpu/Gl.h"
#include "arlight/gpu/ShaderLibrary.h"

namespace arlight::render {

/// The renderer's shader files (gpu's, envmap_gpu's lat-long GLSL, sh_gpu's basis, render's own), with
/// ShaderInterface.h's constants.
gpu::ShaderLibrary rendererShaders();

/// background.vert/.frag: the environment through the camera, or (PLATE) a photograph texel for pixel.
struct BackgroundProgram {
    gpu::Program program;
    gpu::Uniform<glm::mat4> invViewProj;
    gpu::Uniform<glm::mat3> toEnv;
    gpu::Uniform<glm::vec3> cameraPos;
    gpu::Uniform<float> intensity;
    BackgroundProgram(const gpu::ShaderLibrary& lib, bool plate);
};

/// The material uniforms the mesh and shadow programs share (material.glsl).
struct MaterialUniforms {
    gpu::Uniform<int> texOn, texSet, alphaMode;
    gpu::Uniform<glm::mat3> texTransform;
    gpu::Uniform<float> alphaCutoff;
    explicit MaterialUniforms(GLuint program);
};

/// The shadow lookups' uniforms (shadow.glsl), in each program that reads the shadow maps.
struct ShadowUniforms {
    gpu::Uniform<int> count, blockerSamples, filterSamples;
    gpu::Uniform<glm::mat4> matrix;
    gpu::Uniform<glm::mat3> rotation;
    gpu::Uniform<glm::vec4> params;
    gpu::Uniform<glm::vec2> blockerDisc, filterDisc;
    explicit ShadowUniforms(GLuint program);
};

/// What a MeshProgram draws: the object or a drawn ground, shaded, or the shadow catcher's ratio.
enum class MeshVariant { Shaded, Catcher };

/// Where a MeshProgram takes the lights' visibility from (mesh.frag lightVisibility).
enum class VisibilitySource {
    Maps,              ///< the shadow maps' PCSS lookups (shadow.glsl)
    BakedGround,       ///< GROUND_VISIBILITY: a flat ground's, from the texture ShadowMaps::bakeGround baked
    MapsKeptOnScreen,  ///< SCREEN_VISIBILITY_WRITE: the maps' lookups, also written to output 1 (RGBA)
    KeptOnScreen,      ///< SCREEN_VISIBILITY_READ: the same pixel's, as MapsKeptOnScreen wrote them
};

/// mesh.vert/.frag: the shading model (shading.glsl) with the lights and their shadows (shadow.glsl);
/// CATCHER: the shadow catcher's ratio only. textured false (UNTEXTURED): for materials without textures,
/// it reads none (a software rasteriser pays for every slot's read, and the normal map's, even where the
/// slot is off: 6 of the 40 ms of Suzanne's draw at 1280x720 on llvmpipe).
struct MeshProgram {
    gpu::Program program;
    gpu::Uniform<glm::mat4> viewProj, model;
    gpu::Uniform<glm::mat3> normalMatrix, toEnv;
    gpu::Uniform<glm::vec3> cameraPos;
    gpu::Uniform<float> maxLod, intensity, metallic, roughness, reflectance;
    gpu::Uniform<glm::vec4> baseColor;
    MaterialUniforms material;
    gpu::Uniform<glm::vec3> emissive, specularColor;
    gpu::Uniform<float> occlusionStrength, normalScale;
    gpu::Uniform<int> lightCount;
    gpu::Uniform<glm::vec4> lightDir;
    gpu::Uniform<glm::vec3> lightPower;
    ShadowUniforms shadow;
    gpu::Uniform<glm::vec4> groundUv;  // BakedGround: world (x, z) -> the baked texture's uv, xz * xy + zw
    gpu::Uniform<glm::vec4> tracedLights;  // the ground's ray-traced lights (GroundReceiver::tracedLights)
    gpu::Uniform<glm::vec3> shBand4;       // the residual's band-4 irradiance (IblEnvironment::band4)
    MeshProgram(const gpu::ShaderLibrary& lib, MeshVariant variant,
                VisibilitySource visibility = VisibilitySource::Maps, bool textured = true);
};

/// fullscreen.vert + ground_visibility.frag: each shadowed light's visibility over a rectangle of a flat
/// ground (ShadowMaps::bakeGround).
struct GroundVisibilityProgram {
    gpu::Program program;
    ShadowUniforms shadow;
    gpu::Uniform<glm::vec4> groundUv;  // as MeshProgram's
    gpu::Uniform<float> groundHeight;  // world y
    explicit GroundVisibilityProgram(const gpu::ShaderLibrary& lib);
};

/// shadow.vert/.frag: depth from a light, less what a cut-out's alpha removes.
struct ShadowDepthProgram {
    gpu::Program program;
    gpu::Uniform<glm::mat4> lightViewProj, model;
    MaterialUniforms material;
    gpu::Uniform<float> baseAlpha;
    explicit ShadowDepthProgram(const gpu::ShaderLibrary& lib);
};

/// fullscreen.vert + display.frag: a frame encoded to 8-bit sRGB, with FXAA first when `fxaa`.
struct DisplayProgram {
    gpu::Program program;
    gpu::Uniform<float> exposureScale, alphaFloor;
    /// masked (with fxaa): FXAA only where the frame's alpha says the renderer drew (a frame over a plate).
    DisplayProgram(const gpu::ShaderLibrary& lib, bool fxaa, bool masked = false);
};

}  // namespace arlight::render
