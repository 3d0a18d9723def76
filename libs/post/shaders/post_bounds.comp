// The box of a streak source's non-zero texels (Glare.cpp): each invocation scans a column of ROWS texels
// and keeps its own box, each group merges its invocations' in shared memory, then one atomic per side
// merges the group's into the buffer (cleared to {size, -1} by the caller). The streaks are drawn over this
// box grown by their reach (post_rect.vert) and are zero elsewhere: a glare source is a sun, a lamp or a
// highlight, a small part of the frame. (On llvmpipe a group's launch and barriers cost more than its
// texels: groups of 64 columns of 16 rows took a quarter of the time of 16 x 16 texels a group.)
layout(local_size_x = COLUMNS) in;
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
    ivec2 size = textureSize(uSource, 0);
    int x = int(gl_GlobalInvocationID.x), y0 = int(gl_WorkGroupID.y) * ROWS;
    int lo = 0x7fffffff, hi = -1;  // the column's lowest and highest non-zero row
    if (x < size.x)
        for (int y = y0; y < min(y0 + ROWS, size.y); ++y)
            if (texelFetch(uSource, ivec2(x, y), 0).rgb != vec3(0.0)) lo = min(lo, y), hi = max(hi, y);
    if (hi >= 0) {
        atomicMin(sLo[0], x), atomicMin(sLo[1], lo);
        atomicMax(sHi[0], x), atomicMax(sHi[1], hi);
    }
    barrier();
    if (gl_LocalInvocationIndex == 0u && sHi[0] >= 0) {
        atomicMin(box.x, sLo[0]), atomicMin(box.y, sLo[1]);
        atomicMax(box.z, sHi[0]), atomicMax(box.w, sHi[1]);
    }
}
