#include "Programs.h"

#include <span>

#include "ShaderInterface.h"

namespace arlight::gpu::embedded {
std::span<const EmbeddedShader> arlight_envmap_gpu();
std::span<const EmbeddedShader> arlight_sh_gpu();
std::span<const EmbeddedShader> arlight_render();
}  // namespace arlight::gpu::embedded

namespace arlight::render {

gpu::ShaderLibrary rendererShaders() {
    gpu::ShaderLibrary lib;
    lib.add(gpu::embedded::arlight_envmap_gpu());
    lib.add(gpu::embedded::arlight_sh_gpu());
    lib.add(gpu::embedded::arlight_render());
    shader::defineConstants(lib);
    return lib;
}

namespace {
std::vector<std::string> variant(bool on, const char* define) {
    return on ? std::vector<std::string>{define} : std::vector<std::string>{};
}
}  // namespace

MaterialUniforms::MaterialUniforms(GLuint program)
    : texOn(program, "uTexOn"),
      texSet(program, "uTexSet"),
      alphaMode(program, "uAlphaMode"),
      texTransform(program, "uTexTransform"),
      alphaCutoff(program, "uAlphaCutoff") {}

BackgroundProgram::BackgroundProgram(const gpu::ShaderLibrary& lib, bool plate)
    : program(lib.build({"background.vert", "background.frag"}, variant(plate, "PLATE"))),
      invViewProj(program.id(), "uInvViewProj"),
      toEnv(program.id(), "uToEnv"),
      cameraPos(program.id(), "uCameraPos"),
      intensity(program.id(), "uIntensity") {}

ShadowUniforms::ShadowUniforms(GLuint program)
    : count(program, "uShadowCount"),
      blockerSamples(program, "uBlockerSamples"),
      filterSamples(program, "uFilterSamples"),
      matrix(program, "uShadowMatrix"),
      rotation(program, "uShadowRotation"),
      params(program, "uShadowParams"),
      blockerDisc(program, "uBlockerDisc"),
      filterDisc(program, "uFilterDisc") {}

namespace {
std::vector<std::string> meshDefines(MeshVariant v, VisibilitySource visibility, bool textured) {
    std::vector<std::string> defines = variant(v == MeshVariant::Catcher, "CATCHER");
    if (!textured) defines.emplace_back("UNTEXTURED");
    if (visibility == VisibilitySource::BakedGround) defines.emplace_back("GROUND_VISIBILITY");
    if (visibility == VisibilitySource::MapsKeptOnScreen) defines.emplace_back("SCREEN_VISIBILITY_WRITE");
    if (visibility == VisibilitySource::KeptOnScreen) defines.emplace_back("SCREEN_VISIBILITY_READ");
    return defines;
}
}  // namespace

MeshProgram::MeshProgram(const gpu::ShaderLibrary& lib, MeshVariant v, VisibilitySource visibility,
                         bool textured)
    : program(lib.build({"mesh.vert", "mesh.frag"}, meshDefines(v, visibility, textured))),
      viewProj(program.id(), "uViewProj"),
      model(program.id(), "uModel"),
      normalMatrix(program.id(), "uNormalMatrix"),
      toEnv(program.id(), "uToEnv"),
      cameraPos(program.id(), "uCameraPos"),
      maxLod(program.id(), "uMaxLod"),
      intensity(program.id(), "uIntensity"),
      metallic(program.id(), "uMetallic"),
      roughness(program.id(), "uRoughness"),
      reflectance(program.id(), "uReflectance"),
      baseColor(program.id(), "uBaseColor"),
      material(program.id()),
      emissive(program.id(), "uEmissive"),
      specularColor(program.id(), "uSpecularColor"),
      occlusionStrength(program.id(), "uOcclusionStrength"),
      normalScale(program.id(), "uNormalScale"),
      lightCount(program.id(), "uLightCount"),
      lightDir(program.id(), "uLightDir"),
      lightPower(program.id(), "uLightPower"),
      shadow(program.id()),
      groundUv(program.id(), "uGroundUv"),
      tracedLights(program.id(), "uTracedLights"),
      shBand4(program.id(), "uShBand4") {}

GroundVisibilityProgram::GroundVisibilityProgram(const gpu::ShaderLibrary& lib)
    : program(lib.build({"fullscreen.vert", "ground_visibility.frag"})),
      shadow(program.id()),
      groundUv(program.id(), "uGroundUv"),
      groundHeight(program.id(), "uGroundHeight") {}

ShadowDepthProgram::ShadowDepthProgram(const gpu::ShaderLibrary& lib)
    : program(lib.build({"shadow.vert", "shadow.frag"})),
      lightViewProj(program.id(), "uLightViewProj"),
      model(program.id(), "uModel"),
      material(program.id()),
      baseAlpha(program.id(), "uBaseAlpha") {}

DisplayProgram::DisplayProgram(const gpu::ShaderLibrary& lib, bool fxaa, bool masked)
    : program(lib.build(
          {"fullscreen.vert", "display.frag"},
          fxaa ? (masked ? std::vector<std::string>{"FXAA", "MASKED"} : std::vector<std::string>{"FXAA"})
               : std::vector<std::string>{})),
      exposureScale(program.id(), "uExposureScale"),
      alphaFloor(program.id(), "uAlphaFloor") {}

}  // namespace arlight::render
