// Metering, pass 1 of 2 (Post.cpp measureLuminance): per workgroup, the sum of log2(max(L, 1e-6)) and a
// histogram of log2 L over [LOG2_MIN, LOG2_MAX] (zero pixels excluded), over every pixel or a grid of
// at most N x N.
layout(local_size_x = 256) in;
layout(binding = 0) uniform sampler2D uSource;
layout(std430, binding = 1) buffer Histogram { uint histogram[256]; };
layout(std430, binding = 2) writeonly buffer Partials { float partials[]; };
uniform int uGrid;  // 0: every pixel

shared float sSum[256];
shared uint sHist[256];

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

void main() {
    uint lid = gl_LocalInvocationID.x;
    sHist[lid] = 0u;
    memoryBarrierShared();
    barrier();
    ivec2 size = textureSize(uSource, 0);
    float sum = 0.0;
    // Workgroup g takes rows g, g + G, ... of the image (or of the grid), its invocations the columns:
    // no integer division per pixel (it does not vectorise).
    // The grid has at most one cell a pixel on each axis (Post.cpp measureLuminance).
    int cols = uGrid > 0 ? min(uGrid, size.x) : size.x, rows = uGrid > 0 ? min(uGrid, size.y) : size.y;
    for (int r = int(gl_WorkGroupID.x); r < rows; r += int(gl_NumWorkGroups.x)) {
        int y = uGrid > 0 ? min(size.y - 1, int((float(r) + 0.5) * float(size.y) / float(rows))) : r;
        for (int c = int(lid); c < cols; c += 256) {
            int x = uGrid > 0 ? min(size.x - 1, int((float(c) + 0.5) * float(size.x) / float(cols))) : c;
            float l = luminance(texelFetch(uSource, ivec2(x, y), 0).rgb);
            float lg = log2(max(l, 1e-6));
            sum += lg;
            if (l > 0.0) atomicAdd(sHist[clamp(int((lg + 20.0) * (256.0 / 40.0)), 0, 255)], 1u);
        }
    }
    sSum[lid] = sum;
    memoryBarrierShared();
    barrier();
    // One invocation sums the group's: on llvmpipe each barrier of a tree reduction costs more than it
    // saves.
    if (lid == 0u) {
        float total = 0.0;
        for (int i = 0; i < 256; ++i) total += sSum[i];
        partials[gl_WorkGroupID.x] = total;
    }
    if (sHist[lid] > 0u) atomicAdd(histogram[lid], sHist[lid]);
}
