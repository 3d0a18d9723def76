layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in float aAo;  // ambient accessibility (constant 1 when AO is off)
layout(location = 4) in vec2 aUv1;
layout(location = 5) in vec4 aTangent;  // xyz along +u, w: bitangent = w n x t (io/Mesh.h)
layout(location = 6) in vec4 aColor;    // vertex colour (1 when the mesh has none)
layout(location = 7) in vec3 aBounce;   // irradiance the object bounces onto itself (0 when off)
layout(location = 8) in vec3 aGroundLight;  // what the ground under it changes of its light (0 when none)
layout(location = 9) in vec4 aLightHidden;  // the ground's: what the object hides of its traced lights
uniform mat4 uModel;
uniform mat3 uNormalMatrix;
uniform mat4 uViewProj;
out vec3 vWorldPos;
out vec3 vNormal;
out vec2 vUv;
out vec2 vUv1;
out vec4 vTangent;
out vec4 vColor;
out float vAo;
out vec3 vBounce;
#include "shading.glsl"
#ifdef CATCHER
// The ground's light without the object (shading.glsl: receiverLight): the same at every vertex of a flat
// ground, so computed here, not per pixel.
uniform mat3 uToEnv;
// (The caps packed four components to a vec4: the catcher's outputs stay within the 16 vec4 that GL 4.5
// promises.)
flat out vec3 vAmbient;
flat out vec4 vCaps[CAP_VECS];
#endif
void main() {
    vec4 w = uModel * vec4(aPosition, 1.0);
    vWorldPos = w.xyz;
    vNormal = uNormalMatrix * aNormal;
    vUv = aUv;
    vUv1 = aUv1;
    // A tangent follows the surface (the model matrix); a mirroring model matrix flips the bitangent.
    vTangent = vec4(mat3(uModel) * aTangent.xyz, aTangent.w * sign(determinant(mat3(uModel))));
    vColor = aColor;
    vAo = aAo;
    vBounce = aBounce + aGroundLight;
    // The ground's traced lights: what the object takes of them, at the vertex (the pixels take them as
    // unshadowed).
    if (any(greaterThan(uTracedLights, vec4(0.0)))) vBounce -= tracedLightsTaken(aLightHidden);
    gl_Position = uViewProj * w;
#ifdef CATCHER
    vec3 cap[MAX_LIGHTS];
    receiverLight(uToEnv * normalize(vNormal), vAmbient, cap);
    for (int k = 0; k < 3 * MAX_LIGHTS; ++k) vCaps[k / 4][k % 4] = cap[k / 3][k % 3];
#endif
}
