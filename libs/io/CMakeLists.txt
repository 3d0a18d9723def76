arlight_add_module(io
  SOURCES src/ImageIO.cpp src/JsonFile.cpp src/Mesh.cpp src/MeshIO.cpp src/SettingsFile.cpp src/Shapes.cpp src/Tangents.cpp src/GltfCompression.cpp
  PUBLIC_DEPS arlight::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS OpenEXR::OpenEXR PkgConfig::STB TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader draco::draco meshoptimizer::meshoptimizer
  PACKAGES "nlohmann_json 3" "OpenEXR 3" "TinyGLTF" "tinyobjloader" "draco" "meshoptimizer" "PKG STB stb")
arlight_add_test(io_tests SOURCES tests/ImageIOTests.cpp tests/MeshIOTests.cpp tests/TangentTests.cpp DEPS arlight::io OpenEXR::OpenEXR PkgConfig::STB nlohmann_json::nlohmann_json LABELS cpu)
if(ARLIGHT_BUILD_TESTS)
  # Real malformed files the loaders must refuse (small; kept as regression inputs).
  target_compile_definitions(io_tests PRIVATE ARLIGHT_IO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
endif()
