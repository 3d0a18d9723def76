arlight_add_module(sh
  SOURCES src/Basis.cpp src/Band4.cpp src/Projection.cpp src/Irradiance.cpp src/Lights.cpp src/Interchange.cpp
  PUBLIC_DEPS arlight::envmap
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  PACKAGES "nlohmann_json 3")
arlight_add_test(sh_tests SOURCES tests/ShTests.cpp tests/GroundTruthTests.cpp tests/LightsTests.cpp tests/InterchangeTests.cpp DEPS arlight::sh LABELS cpu)
if(TARGET sh_tests)
  target_compile_definitions(sh_tests PRIVATE ARLIGHT_SH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
endif()

# The GPU projection (OpenGL 4.5 compute), a separate target so that the CPU module needs no GL.
if(ARLIGHT_WITH_GPU)
  arlight_add_module(sh_gpu
    SOURCES src/GpuProjection.cpp
    PUBLIC_DEPS arlight::sh
    PRIVATE_DEPS arlight::gpu arlight::envmap_gpu)
  arlight_embed_shaders(arlight_sh_gpu FILES shaders/sh_basis.glsl shaders/sh_project.comp shaders/sh_reduce.comp)
endif()
