// The environment seen through the camera: the view ray of each pixel looks up the lat-long map.
#include "latlong.glsl"
noperspective in vec4 vRay;  // world point on the far plane, homogeneous (see background.vert)
layout(location = 0) out vec4 oColor;
layout(binding = UNIT_ENV) uniform sampler2D uEnv;
uniform vec3 uCameraPos;
uniform mat3 uToEnv;  // world direction -> direction in the environment map (the probe's rotation)
uniform float uIntensity;
#ifdef PLATE
// A background plate (a photograph, the frame's size, row 0 at the top) replaces the environment, pixel
// for pixel: the composite shows it exactly where nothing covers it. Its alpha is 0: the frame's alpha is
// then the coverage of what the renderer drew over it (the catcher multiplies it by 1), which the display
// pass's FXAA keeps to (display.frag).
layout(binding = UNIT_PLATE) uniform sampler2D uPlate;
#endif

void main() {
#ifdef PLATE
    ivec2 size = textureSize(uPlate, 0);
    oColor = vec4(texelFetch(uPlate, ivec2(gl_FragCoord.x, size.y - 1 - int(gl_FragCoord.y)), 0).rgb, 0.0);
#else
    vec3 d = uToEnv * normalize(vRay.xyz / vRay.w - uCameraPos);
    oColor = vec4(textureLod(uEnv, latlongUv(d), 0.0).rgb * uIntensity, 1.0);
#endif
}
