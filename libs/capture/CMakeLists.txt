arlight_add_module(capture
  SOURCES src/Brackets.cpp src/MirrorBall.cpp src/Sequence.cpp src/Video.cpp src/Plate.cpp src/Calibration.cpp src/CalibrationFile.cpp src/Pose.cpp src/Lens.cpp src/PlateLook.cpp src/H264Writer.cpp
  PUBLIC_DEPS arlight::core arlight::envmap arlight::io
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs opencv_photo opencv_videoio opencv_calib3d opencv_aruco PkgConfig::EXIF PkgConfig::LIBAV nlohmann_json::nlohmann_json yaml-cpp tinyxml2::tinyxml2
  PACKAGES "OpenCV 4 COMPONENTS core imgproc imgcodecs photo videoio calib3d aruco" "PKG EXIF libexif" "PKG LIBAV libavcodec libavformat libavutil libswscale" "nlohmann_json 3" "yaml-cpp" "tinyxml2")
arlight_add_test(capture_tests SOURCES tests/BracketsTests.cpp tests/SequenceTests.cpp tests/CalibrationTests.cpp tests/PoseTests.cpp tests/VideoTests.cpp tests/LensTests.cpp tests/PlateLookTests.cpp DEPS arlight::capture arlight::io arlight::core_testing opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs opencv_videoio opencv_aruco PkgConfig::EXIF LABELS cpu)
if(ARLIGHT_BUILD_TESTS)
  # Real malformed files the readers must refuse (small; kept as regression inputs).
  target_compile_definitions(capture_tests PRIVATE ARLIGHT_CAPTURE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
endif()
if(ARLIGHT_WITH_GPU)
  # The plate's composite on the GPU (its CPU reference: PlateLook.cpp).
  arlight_add_module(capture_gpu
    SOURCES src/GpuPlateComposite.cpp
    PUBLIC_DEPS arlight::capture
    PRIVATE_DEPS arlight::gpu)
  arlight_embed_shaders(arlight_capture_gpu FILES shaders/plate_look.glsl shaders/plate_touched.comp shaders/plate_encode.frag
    shaders/plate_blur.frag shaders/plate_composite.frag)
  arlight_add_test(capture_gpu_tests SOURCES tests/MirrorBallTests.cpp tests/LensRenderTests.cpp tests/GpuPlateCompositeTests.cpp DEPS arlight::capture arlight::capture_gpu arlight::render arlight::io arlight::gpu_testing opencv_calib3d LABELS gpu)
endif()
