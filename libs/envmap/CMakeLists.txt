arlight_add_module(envmap
  SOURCES src/Projection.cpp src/EnvMap.cpp src/Prefilter.cpp src/Synthetic.cpp
  PUBLIC_DEPS arlight::core arlight::io)
arlight_add_test(envmap_tests SOURCES tests/EnvMapTests.cpp tests/PrefilterTests.cpp DEPS arlight::envmap LABELS cpu)
