# The command line: one file per command (commands/, the probe tools in commands/probe/), the viewer in
# viewer/, the benchmarks in bench/ (arlight_benchmarks).
add_executable(arlight main.cpp Commands.cpp SettingFlags.cpp
  commands/Render.cpp commands/Tonemap.cpp commands/Sh.cpp commands/Ao.cpp commands/Pose.cpp commands/Diff.cpp
  commands/Bench.cpp commands/Settings.cpp
  commands/probe/Probe.cpp commands/probe/Convert.cpp commands/probe/Lights.cpp commands/probe/Irradiance.cpp
  commands/probe/Merge.cpp commands/probe/Unwrap.cpp commands/probe/Bake.cpp commands/probe/FromArcore.cpp
  viewer/ViewCommand.cpp viewer/Viewer.cpp viewer/Controls.cpp viewer/Panel.cpp viewer/Input.cpp viewer/Script.cpp)
target_link_libraries(arlight PRIVATE arlight::sources arlight::capture arlight::render arlight::post arlight::ao
                                      arlight::ao_gpu arlight::gpu arlight::sh arlight::envmap arlight::io
                                      arlight_benchmarks CLI11::CLI11 nlohmann_json::nlohmann_json
                                      PkgConfig::EPOXY PkgConfig::GLFW PkgConfig::IMGUI)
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
                                     ${CMAKE_BINARY_DIR}/test-output/golden
                                     ${CMAKE_SOURCE_DIR}/libs/io/tests/data/corpus)
  set_tests_properties(golden_tests PROPERTIES LABELS "gpu;cli" TIMEOUT 1800)
  # The settings reference in the docs, generated from the declarations (ARLIGHT_UPDATE_DOCS=1 rewrites it).
  add_test(NAME docs_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/docs_tests.sh $<TARGET_FILE:arlight>
                                   ${PROJECT_SOURCE_DIR}/docs ${CMAKE_BINARY_DIR}/test-output/docs)
  set_tests_properties(docs_tests PROPERTIES LABELS "cli;docs" TIMEOUT 600)
  # The package: install into a temporary prefix, build and run examples/ against it.
  add_test(NAME install_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_tests.sh ${CMAKE_BINARY_DIR}
                                      ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-output/install)
  set_tests_properties(install_tests PROPERTIES LABELS "gpu;install" TIMEOUT 1800)
  # The viewer in a window on a virtual X display (xvfb-run, from scripts/install-deps.sh).
  add_test(NAME viewer_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer_tests.sh $<TARGET_FILE:arlight>
                                     ${ARLIGHT_ASSET_DIR} ${CMAKE_BINARY_DIR}/test-output/viewer)
  set_tests_properties(viewer_tests PROPERTIES LABELS "gpu;viewer" TIMEOUT 1200)
endif()
