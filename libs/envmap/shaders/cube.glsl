// Direction of GL cube face `face` at face point st in [0, 1]^2 (t = 0: the first row), per the GL
// specification's face table (GpuPrefilter.cpp: glCubeDirection is the same on the CPU).
vec3 glCubeDirection(int face, vec2 st) {
    float sc = 2.0 * st.x - 1.0, tc = 2.0 * st.y - 1.0;
    if (face == 0) return vec3(1.0, -tc, -sc);
    if (face == 1) return vec3(-1.0, -tc, sc);
    if (face == 2) return vec3(sc, 1.0, tc);
    if (face == 3) return vec3(sc, -1.0, -tc);
    if (face == 4) return vec3(sc, -tc, 1.0);
    return vec3(-sc, -tc, -1.0);
}
