arlight_add_module(gpu
  SOURCES src/Context.cpp src/Gl.cpp src/ShaderLibrary.cpp
  PUBLIC_DEPS arlight::core PkgConfig::EPOXY PkgConfig::EGL
  PACKAGES "PKG EPOXY epoxy" "PKG EGL egl")
# Shader files every GPU module may build with (a ShaderLibrary starts with them).
arlight_embed_shaders(arlight_gpu FILES shaders/fullscreen.vert shaders/srgb.glsl)
arlight_add_test(gpu_tests SOURCES tests/GpuTests.cpp DEPS arlight::gpu LABELS gpu)

# The GoogleTest fixture shared by the GPU tests of every module.
if(ARLIGHT_BUILD_TESTS)
  add_library(arlight_gpu_testing INTERFACE)
  add_library(arlight::gpu_testing ALIAS arlight_gpu_testing)
  target_include_directories(arlight_gpu_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing)
  target_link_libraries(arlight_gpu_testing INTERFACE arlight::gpu GTest::gtest)
endif()
