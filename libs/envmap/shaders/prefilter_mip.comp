// Per-frame specular prefilter: the next level of the source cube's mip chain, each texel the mean of the
// 2 x 2 texels under it in every face (the CPU reference's downsample, and GL's box filter, without
// glGenerateMipmap's per-face blits).
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba16f, binding = 1) readonly uniform imageCube uFiner;
layout(rgba16f, binding = 0) writeonly uniform imageCube uCoarser;
uniform int uSize;  // side of the level written

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    if (p.x >= uSize || p.y >= uSize) return;
    ivec3 q = ivec3(2 * p.xy, p.z);
    vec4 s = imageLoad(uFiner, q) + imageLoad(uFiner, q + ivec3(1, 0, 0)) + imageLoad(uFiner, q + ivec3(0, 1, 0)) + imageLoad(uFiner, q + ivec3(1, 1, 0));
    imageStore(uCoarser, p, 0.25 * s);
}
