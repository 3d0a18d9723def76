arlight_add_module(render
  SOURCES src/Camera.cpp src/Shading.cpp src/Scene.cpp src/SceneFile.cpp src/Deformation.cpp src/PlateMatch.cpp
          src/Renderer.cpp src/Environment.cpp src/ObjectMesh.cpp src/GroundReceiver.cpp src/ShadowMaps.cpp
          src/FrameTargets.cpp src/SkyRegions.cpp src/Plate.cpp src/Programs.cpp src/GlUpload.cpp
  PUBLIC_DEPS arlight::sh arlight::envmap arlight::io arlight::ao arlight::post
  PRIVATE_DEPS arlight::gpu arlight::ao_gpu arlight::post_gpu arlight::sh_gpu arlight::envmap_gpu)
arlight_embed_shaders(arlight_render FILES
  shaders/shading.glsl shaders/background.vert shaders/background.frag shaders/mesh.vert shaders/mesh.frag
  shaders/display.frag shaders/shadow.vert shaders/shadow.frag shaders/shadow.glsl shaders/material.glsl
  shaders/ground_visibility.frag)
arlight_add_test(render_tests SOURCES tests/RenderTests.cpp tests/MaterialTests.cpp tests/ShadowTests.cpp tests/ArTests.cpp tests/PassTests.cpp tests/CyclesShadowTests.cpp tests/CyclesShadingTests.cpp DEPS arlight::render arlight::gpu_testing LABELS gpu)
arlight_add_test(shading_tests SOURCES tests/ShadingTests.cpp tests/PlateMatchTests.cpp DEPS arlight::render LABELS cpu)
arlight_add_test(scene_file_tests SOURCES tests/SceneFileTests.cpp DEPS arlight::render LABELS cpu)
if(ARLIGHT_BUILD_TESTS AND ARLIGHT_WITH_GPU)
  # Path-traced references (scripts/blender/shadow-reference.py).
  target_compile_definitions(render_tests PRIVATE ARLIGHT_RENDER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
endif()
