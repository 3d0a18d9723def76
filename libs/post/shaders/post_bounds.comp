// The box of a streak source's non-zero texels (Glare.cpp): each group finds its own in shared memory,
// then one atomic per side merges it into the buffer (cleared to {size, -1} by the caller). The streaks are
// drawn over this box grown by their reach (post_rect.vert) and are zero elsewhere: a glare source is a
// sun, a lamp or a highlight, a small part of the frame.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSource;
layout(std430, binding = 3) buffer Box {
    ivec4 box;  // lowest x, lowest y, highest x, highest y (inclusive); empty: highest < lowest
};
shared int sLo[2], sHi[2];
void main() {
    if (gl_LocalInvocationIndex == 0u) {
        sLo[0] = sLo[1] = 0x7fffffff;
        sHi[0] = sHi[1] = -1;
    }
    barrier();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (all(lessThan(p, textureSize(uSource, 0))) && texelFetch(uSource, p, 0).rgb != vec3(0.0)) {
        atomicMin(sLo[0], p.x), atomicMin(sLo[1], p.y);
        atomicMax(sHi[0], p.x), atomicMax(sHi[1], p.y);
    }
    barrier();
    if (gl_LocalInvocationIndex == 0u && sHi[0] >= 0) {
        atomicMin(box.x, sLo[0]), atomicMin(box.y, sLo[1]);
        atomicMax(box.z, sHi[0]), atomicMax(box.w, sHi[1]);
    }
}
