#pragma once
// The constants that the renderer's C++ and its GLSL share, in one list: array sizes, texture units and
// buffer binding points. Renderer injects each as `#define NAME VALUE` into every program it builds
// (gpu::ShaderLibrary::define), and binds by the same names here, so neither side can drift.

#include "arlight/gpu/ShaderLibrary.h"
#include "arlight/render/Renderer.h"

// X(NAME, VALUE): the shared constants.
#define ARLIGHT_RENDER_SHADER_CONSTANTS(X)                                                      \
    X(MAX_LIGHTS, 8)                      /* lights shaded per pixel (the brightest first) */   \
    X(CAP_VECS, (3 * MAX_LIGHTS + 3) / 4) /* vec4s holding MAX_LIGHTS caps (mesh.vert) */       \
    X(MAX_SHADOWS, kMaxShadowedLights)    /* shadow-map layers */                               \
    X(UNIT_ENV, 0)                        /* lat-long radiance; compute passes' source */       \
    X(UNIT_PLATE, 1)                      /* background plate */                                \
    X(UNIT_PREFILTERED, 1)                /* prefiltered specular cube */                       \
    X(UNIT_DFG, 2)                        /* split-sum DFG table */                             \
    X(UNIT_BASE_COLOR, 3)                 /* material base-colour texture */                    \
    X(UNIT_METAL_ROUGH, 4)                /* material metallic-roughness texture */             \
    X(UNIT_SHADOW_DEPTH, 5)               /* shadow maps, nearest depth */                      \
    X(UNIT_SHADOW_COMPARE, 6)             /* shadow maps, bilinear comparison */                \
    X(UNIT_EMISSIVE, 7)                   /* material emissive texture */                       \
    X(UNIT_OCCLUSION, 8)                  /* material baked-occlusion texture */                \
    X(UNIT_NORMAL, 9)                     /* material normal map */                             \
    X(UNIT_GROUND_VISIBILITY, 10)         /* the lights' visibility baked over the ground */    \
    X(UNIT_SCREEN_VISIBILITY, 11)         /* the object's lights' visibility kept on screen */  \
    X(TEX_BASE_COLOR, 0)                  /* material texture slots (uTexOn[], uTexSet[]...) */ \
    X(TEX_METAL_ROUGH, 1)                                                                       \
    X(TEX_NORMAL, 2)                                                                            \
    X(TEX_OCCLUSION, 3)                                                                         \
    X(TEX_EMISSIVE, 4)                                                                          \
    X(TEX_SLOTS, 5)                                                                             \
    X(ALPHA_OPAQUE, 0) /* io::AlphaMode, as uAlphaMode */                                       \
    X(ALPHA_MASK, 1)                                                                            \
    X(ALPHA_BLEND, 2)                                                                           \
    X(UBO_COEFFS, 1) /* SH radiance and irradiance coefficients (sh::GpuProjection's buffer) */

namespace arlight::render::shader {

#define ARLIGHT_X(name, value) inline constexpr int name = value;
ARLIGHT_RENDER_SHADER_CONSTANTS(ARLIGHT_X)
#undef ARLIGHT_X

/// Injects every shared constant into `library`'s programs.
inline void defineConstants(gpu::ShaderLibrary& library) {
#define ARLIGHT_X(name, value) library.define(#name, name);
    ARLIGHT_RENDER_SHADER_CONSTANTS(ARLIGHT_X)
#undef ARLIGHT_X
}

}  // namespace arlight::render::shader
