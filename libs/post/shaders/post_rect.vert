// Two triangles over the box of post_bounds.comp grown by uGrow texels on each side, within the target
// (uSize texels): a pass that is zero outside that box draws only there. An empty box gives no pixel.
layout(std140, binding = 1) uniform Box {
    ivec4 box;  // lowest x, lowest y, highest x, highest y (inclusive)
};
uniform vec2 uGrow, uSize;
void main() {
    vec2 lo = max(vec2(box.xy) - uGrow, vec2(0.0)), hi = min(vec2(box.zw) + 1.0 + uGrow, uSize);
    hi = max(hi, lo);  // (empty: every corner the same point)
    const vec2 corners[6] = vec2[6](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(1, 0), vec2(1, 1), vec2(0, 1));
    vec2 c = mix(lo, hi, corners[gl_VertexID]);
    gl_Position = vec4(c / uSize * 2.0 - 1.0, 0.0, 1.0);
}
