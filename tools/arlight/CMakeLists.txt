add_executable(arlight main.cpp RenderCommand.cpp ShCommand.cpp ProbeCommand.cpp BenchCommand.cpp BenchAo.cpp BenchPost.cpp BenchLights.cpp BenchProbe.cpp BenchAr.cpp BenchFrame.cpp PoseCommand.cpp AoCommand.cpp TonemapCommand.cpp SceneSources.cpp DiffCommand.cpp SettingFlags.cpp
  viewer/Viewer.cpp viewer/Controls.cpp viewer/Panel.cpp viewer/Input.cpp viewer/Script.cpp viewer/ViewCommand.cpp)
target_link_libraries(arlight PRIVATE arlight::capture arlight::render arlight::post arlight::ao arlight::ao_gpu arlight::gpu arlight::sh arlight::envmap arlight::io CLI11::CLI11
                                      nlohmann_json::nlohmann_json PkgConfig::EPOXY PkgConfig::GLFW PkgConfig::IMGUI)
arlight_target_defaults(arlight)
install(TARGETS arlight RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tool)

# End-to-end: the command line on the shipped assets and on malformed files.
if(ARLIGHT_BUILD_TESTS)
  add_test(NAME cli_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_tests.sh $<TARGET_FILE:arlight>
                                  ${ARLIGHT_ASSET_DIR} ${CMAKE_BINARY_DIR}/test-output/cli)
  set_tests_properties(cli_tests PROPERTIES LABELS "gpu;cli" TIMEOUT 1800)
  # Golden images of the demo scenes and the features (ARLIGHT_UPDATE_GOLDEN=1 rewrites them).
  add_test(NAME golden_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/golden_tests.sh $<TARGET_FILE:arlight>
                                     ${ARLIGHT_ASSET_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/tests/golden
                                     ${CMAKE_BINARY_DIR}/test-output/golden)
  set_tests_properties(golden_tests PROPERTIES LABELS "gpu;cli" TIMEOUT 1800)
  # The package: install into a temporary prefix, build and run examples/ against it.
  add_test(NAME install_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_tests.sh ${CMAKE_BINARY_DIR}
                                      ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-output/install)
  set_tests_properties(install_tests PROPERTIES LABELS "gpu;install" TIMEOUT 1800)
  # The viewer in a window on a virtual X display (xvfb-run, from scripts/install-deps.sh).
  add_test(NAME viewer_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer_tests.sh $<TARGET_FILE:arlight>
                                     ${ARLIGHT_ASSET_DIR} ${CMAKE_BINARY_DIR}/test-output/viewer)
  set_tests_properties(viewer_tests PROPERTIES LABELS "gpu;viewer" TIMEOUT 1200)
endif()
