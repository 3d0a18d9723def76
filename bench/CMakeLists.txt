# The one home of arlight's benchmarks: the frame benchmarks behind `arlight bench` (frame/, on GL), and
# the Google Benchmark programs of the CPU paths.
if(ARLIGHT_WITH_GPU)
  add_library(arlight_benchmarks STATIC frame/Ibl.cpp frame/Ao.cpp frame/Post.cpp frame/Lights.cpp frame/Probe.cpp
                                        frame/Ar.cpp frame/Frame.cpp)
  target_include_directories(arlight_benchmarks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/frame)
  target_link_libraries(arlight_benchmarks PRIVATE arlight::render arlight::capture arlight::capture_gpu arlight::ao_gpu arlight::post_gpu arlight::gpu
                                                   arlight::sh arlight::envmap arlight::io arlight::ao
                                                   nlohmann_json::nlohmann_json PkgConfig::EPOXY)
  arlight_target_defaults(arlight_benchmarks)
endif()

if(ARLIGHT_BUILD_BENCH)
  add_executable(arlight_bench_cpu BenchCpu.cpp)
  target_link_libraries(arlight_bench_cpu PRIVATE arlight::sh arlight::envmap arlight::io arlight::ao benchmark::benchmark nlohmann_json::nlohmann_json)
  target_compile_definitions(arlight_bench_cpu PRIVATE ARLIGHT_ASSET_DIR="${ARLIGHT_ASSET_DIR}")
  arlight_target_defaults(arlight_bench_cpu)
endif()
