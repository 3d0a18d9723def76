arlight_add_module(sh
  SOURCES src/Basis.cpp src/Projection.cpp src/Irradiance.cpp src/Lights.cpp src/Interchange.cpp
  PUBLIC_DEPS arlight::envmap
  PRIVATE_DEPS nlohmann_json::nlohmann_json
  PACKAGES "nlohmann_json 3")
arlight_add_test(sh_tests SOURCES tests/ShTests.cpp tests/GroundTruthTests.cpp tests/LightsTests.cpp tests/InterchangeTests.cpp DEPS arlight::sh LABELS cpu)
