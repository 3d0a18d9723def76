arlight_add_module(render
  SOURCES src/Camera.cpp src/Shading.cpp src/Renderer.cpp src/Scene.cpp src/SceneFile.cpp src/Deformation.cpp src/PlateMatch.cpp
  PUBLIC_DEPS arlight::sh arlight::envmap arlight::io arlight::ao arlight::post
  PRIVATE_DEPS arlight::gpu arlight::ao_gpu arlight::post_gpu)
arlight_embed_shaders(arlight_render FILES
  shaders/common.glsl shaders/shading.glsl shaders/sh_project.comp shaders/sh_reduce.comp
  shaders/background.vert shaders/background.frag shaders/mesh.vert shaders/mesh.frag shaders/display.frag
  shaders/shadow.vert shaders/shadow.frag shaders/shadow.glsl
  shaders/cube.glsl shaders/prefilter_base.comp shaders/prefilter_mip.comp shaders/prefilter_ggx.comp)
arlight_add_test(render_tests SOURCES tests/RenderTests.cpp DEPS arlight::render arlight::gpu_testing LABELS gpu)
arlight_add_test(shading_tests SOURCES tests/ShadingTests.cpp DEPS arlight::render LABELS cpu)
arlight_add_test(scene_file_tests SOURCES tests/SceneFileTests.cpp DEPS arlight::render LABELS cpu)
