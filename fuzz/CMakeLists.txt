# libFuzzer targets, one per loader (the "fuzz" preset; scripts/fuzz.sh runs them). Each reads what a user
# could hand arlight and may only return or throw arlight::Error (FuzzInput.h). Seeds, and every finding
# once fixed, are kept in seeds/<target>/.
function(arlight_add_fuzzer name)
  add_executable(fuzz_${name} ${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  arlight_target_defaults(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY ARLIGHT_FUZZERS fuzz_${name})
endfunction()

arlight_add_fuzzer(image arlight::io)
arlight_add_fuzzer(obj arlight::io)
arlight_add_fuzzer(gltf arlight::io)
arlight_add_fuzzer(glb arlight::io)
arlight_add_fuzzer(directions arlight::io)
arlight_add_fuzzer(calibration arlight::capture)
arlight_add_fuzzer(response arlight::capture)
arlight_add_fuzzer(arcore arlight::sh)
if(ARLIGHT_WITH_GPU)
  arlight_add_fuzzer(scene arlight::render)
endif()

get_property(fuzzers GLOBAL PROPERTY ARLIGHT_FUZZERS)
add_custom_target(fuzzers DEPENDS ${fuzzers})
