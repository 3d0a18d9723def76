arlight_add_module(core
  SOURCES src/Error.cpp src/Log.cpp src/Parallel.cpp src/Color.cpp src/AtomicFile.cpp src/Math.cpp src/ImageCompare.cpp src/Assets.cpp src/Settings.cpp
  PUBLIC_DEPS glm::glm Threads::Threads
  PACKAGES "glm" "Threads")
arlight_add_test(core_tests SOURCES tests/CoreTests.cpp DEPS arlight::core LABELS cpu)

# Helpers shared by the tests of every module (arlight/testing/...).
if(ARLIGHT_BUILD_TESTS)
  add_library(arlight_core_testing INTERFACE)
  add_library(arlight::core_testing ALIAS arlight_core_testing)
  target_include_directories(arlight_core_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing)
  target_link_libraries(arlight_core_testing INTERFACE arlight::core)
endif()
