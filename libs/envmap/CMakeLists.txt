arlight_add_module(envmap
  SOURCES src/Projection.cpp src/EnvMap.cpp src/Prefilter.cpp src/Synthetic.cpp
  PUBLIC_DEPS arlight::core arlight::io)
arlight_add_test(envmap_tests SOURCES tests/EnvMapTests.cpp tests/PrefilterTests.cpp DEPS arlight::envmap LABELS cpu)

# The GPU prefilter (OpenGL 4.5 compute) and the lat-long convention's GLSL, a separate target so that the
# CPU module needs no GL.
if(ARLIGHT_WITH_GPU)
  arlight_add_module(envmap_gpu
    SOURCES src/GpuPrefilter.cpp
    PUBLIC_DEPS arlight::envmap
    PRIVATE_DEPS arlight::gpu)
  arlight_embed_shaders(arlight_envmap_gpu FILES
    shaders/latlong.glsl shaders/cube.glsl shaders/prefilter_base.comp shaders/prefilter_mip.comp
    shaders/prefilter_ggx.comp)
endif()
