arlight_add_module(post
  SOURCES src/Post.cpp src/Adaptation.cpp src/PostSchema.cpp
  PUBLIC_DEPS arlight::core glm::glm
  PACKAGES "glm")
arlight_add_test(post_tests SOURCES tests/PostTests.cpp DEPS arlight::post arlight::io LABELS cpu)

if(ARLIGHT_WITH_GPU)
  arlight_add_module(post_gpu
    SOURCES src/GpuPost.cpp src/gpu/PostPasses.cpp src/gpu/Metering.cpp src/gpu/PaperBloom.cpp src/gpu/ModernBloom.cpp
            src/gpu/Glare.cpp
    PUBLIC_DEPS arlight::post
    PRIVATE_DEPS arlight::gpu)
  arlight_embed_shaders(arlight_post_gpu FILES
    shaders/post_common.glsl shaders/post_bright.frag shaders/post_down2.frag shaders/post_blur.frag
    shaders/post_down13.frag shaders/post_tent.frag shaders/post_glare.frag shaders/post_final.frag
    shaders/post_meter.comp shaders/post_exposure.comp shaders/post_bounds.comp shaders/post_rect.vert)
  arlight_add_test(post_gpu_tests SOURCES tests/GpuPostTests.cpp DEPS arlight::post_gpu arlight::gpu_testing arlight::io LABELS gpu)
endif()
