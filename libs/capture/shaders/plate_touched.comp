// The rectangle of the render the layers touch (after the look, as the composite tests it): the smallest
// and largest x and y of such pixels, in GL's texel coordinates; (max < min) when none.
#include "plate_look.glsl"
layout(local_size_x = 64) in;
layout(binding = 0) uniform sampler2D uObject;
layout(binding = 1) uniform sampler2D uShadow;
layout(std430, binding = 0) buffer Touched {
    int bounds[4];  // min x, min y, max x, max y
};

// One invocation a row: its first and last touched pixels, then one update of the bounds.
void main() {
    int y = int(gl_GlobalInvocationID.x);
    ivec2 size = textureSize(uObject, 0);
    if (y >= size.y) return;
    int first = -1, last = -1;
    for (int x = 0; x < size.x; ++x)
        if (!untouched(lookObject(texelFetch(uObject, ivec2(x, y), 0)), lookRatio(texelFetch(uShadow, ivec2(x, y), 0).rgb))) {
            if (first < 0) first = x;
            last = x;
        }
    if (first < 0) return;
    atomicMin(bounds[0], first), atomicMax(bounds[2], last);
    atomicMin(bounds[1], y), atomicMax(bounds[3], y);
}
