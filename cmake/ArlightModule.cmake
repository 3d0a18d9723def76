# Helpers shared by every module: warnings, sanitizers, tests, shader embedding and installation.

include(GNUInstallDirs)

set(ARLIGHT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Werror)
set(ARLIGHT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/arlight)

# Flags applied to every arlight target.
function(arlight_target_defaults target)
  target_compile_options(${target} PRIVATE ${ARLIGHT_WARNINGS})
  if(ARLIGHT_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(ARLIGHT_FUZZ)
    # Coverage for libFuzzer in every arlight target; the fuzz targets themselves link -fsanitize=fuzzer.
    # (-Wno-pass-failed: the sanitizers keep clang from vectorising the "omp simd" loops.)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -Wno-pass-failed
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# arlight_add_module(NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ... PACKAGES ...)
# Defines target arlight_<NAME> (alias arlight::<NAME>) from libs/<NAME>/{include,src}, and installs it as
# the component <NAME> of find_package(arlight): its library, its public headers, and a file
# arlight-<NAME>.cmake that finds what it needs first - the arlight modules among its deps (their own
# component files) and the third-party PACKAGES, one string each: "Name [args...]" for find_dependency,
# or "PKG <prefix> <module>" for a pkg-config module (target PkgConfig::<prefix>).
function(arlight_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS;PACKAGES" ${ARGN})
  add_library(arlight_${name} STATIC ${M_SOURCES})
  add_library(arlight::${name} ALIAS arlight_${name})
  target_include_directories(arlight_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(arlight_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  set_target_properties(arlight_${name} PROPERTIES EXPORT_NAME ${name})
  arlight_target_defaults(arlight_${name})

  # Installation: the library, the headers, and the component file.
  install(TARGETS arlight_${name} EXPORT arlight-${name}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT ${name})
  endif()
  install(EXPORT arlight-${name}-targets NAMESPACE arlight:: DESTINATION ${ARLIGHT_INSTALL_CMAKEDIR})
  set(text "# The arlight component '${name}': what it needs, then its target arlight::${name}.\ninclude_guard(GLOBAL)\ninclude(CMakeFindDependencyMacro)\n")
  foreach(dep ${M_PUBLIC_DEPS} ${M_PRIVATE_DEPS})
    if(dep MATCHES "^arlight::(.+)$")
      string(APPEND text "include(\${CMAKE_CURRENT_LIST_DIR}/arlight-${CMAKE_MATCH_1}.cmake)\n")
    endif()
  endforeach()
  foreach(pkg ${M_PACKAGES})
    separate_arguments(words UNIX_COMMAND "${pkg}")
    list(GET words 0 first)
    if(first STREQUAL "PKG")
      list(GET words 1 prefix)
      list(SUBLIST words 2 -1 modules)
      list(JOIN modules " " module)
      string(APPEND text "if(NOT TARGET PkgConfig::${prefix})\n  find_dependency(PkgConfig)\n"
                         "  pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET ${module})\nendif()\n")
    else()
      string(APPEND text "find_dependency(${pkg})\n")
    endif()
  endforeach()
  string(APPEND text "include(\${CMAKE_CURRENT_LIST_DIR}/arlight-${name}-targets.cmake)\n")
  file(WRITE ${PROJECT_BINARY_DIR}/package/arlight-${name}.cmake "${text}")
  install(FILES ${PROJECT_BINARY_DIR}/package/arlight-${name}.cmake DESTINATION ${ARLIGHT_INSTALL_CMAKEDIR})
  set_property(GLOBAL APPEND PROPERTY ARLIGHT_MODULES ${name})
endfunction()

# arlight_add_test(NAME SOURCES ... DEPS ... LABELS ...)
# A GoogleTest executable registered with CTest; LABELS is "cpu" or "gpu" (and optionally "cli").
function(arlight_add_test name)
  if(NOT ARLIGHT_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ARLIGHT_ASSET_DIR="${ARLIGHT_ASSET_DIR}"
                                             ARLIGHT_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
  arlight_target_defaults(${name})
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT 1800)
endfunction()

# arlight_embed_shaders(TARGET FILES ...)
# Embeds GLSL files into TARGET: defines arlight::gpu::embedded::<TARGET>(), a span of {name, source},
# which the module hands to gpu::ShaderLibrary (no shader files are needed beside the binary).
function(arlight_embed_shaders target)
  cmake_parse_arguments(E "" "" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}_shaders.cpp)
  set(abs_files "")
  foreach(f ${E_FILES})
    list(APPEND abs_files ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  endforeach()
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DFILES="${abs_files}" -DSYMBOL=${target}
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
    DEPENDS ${abs_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
    COMMENT "Embedding shaders for ${target}")
  target_sources(${target} PRIVATE ${out})
endfunction()
