arlight_add_module(core
  SOURCES src/Error.cpp src/Log.cpp src/Parallel.cpp src/Color.cpp src/AtomicFile.cpp src/Math.cpp src/ImageCompare.cpp src/Assets.cpp src/Settings.cpp
  PUBLIC_DEPS glm::glm Threads::Threads
  PACKAGES "glm" "Threads")
arlight_add_test(core_tests SOURCES tests/CoreTests.cpp DEPS arlight::core LABELS cpu)
