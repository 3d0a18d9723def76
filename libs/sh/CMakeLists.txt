arlight_add_module(sh
  SOURCES src/Basis.cpp src/Projection.cpp src/Irradiance.cpp src/Lights.cpp
  PUBLIC_DEPS arlight::envmap)
arlight_add_test(sh_tests SOURCES tests/ShTests.cpp tests/GroundTruthTests.cpp tests/LightsTests.cpp DEPS arlight::sh LABELS cpu)
