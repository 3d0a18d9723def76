arlight_add_module(capture
  SOURCES src/Brackets.cpp src/MirrorBall.cpp src/Sequence.cpp src/Video.cpp src/Plate.cpp src/Calibration.cpp src/Pose.cpp
  PUBLIC_DEPS arlight::core arlight::envmap arlight::io
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs opencv_photo opencv_videoio opencv_calib3d opencv_aruco PkgConfig::EXIF nlohmann_json::nlohmann_json
  PACKAGES "OpenCV 4 COMPONENTS core imgproc imgcodecs photo videoio calib3d aruco" "PKG EXIF libexif" "nlohmann_json 3")
arlight_add_test(capture_tests SOURCES tests/BracketsTests.cpp tests/SequenceTests.cpp tests/CalibrationTests.cpp tests/PoseTests.cpp tests/VideoTests.cpp DEPS arlight::capture arlight::io opencv_core opencv_imgcodecs opencv_videoio opencv_aruco PkgConfig::EXIF LABELS cpu)
if(ARLIGHT_WITH_GPU)
  arlight_add_test(capture_gpu_tests SOURCES tests/MirrorBallTests.cpp DEPS arlight::capture arlight::render arlight::gpu_testing LABELS gpu)
endif()
