# Programs built against an installed arlight, as a user's project would:
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build/examples
cmake_minimum_required(VERSION 3.25)
project(arlight_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The CPU lighting modules alone: no OpenCV, Embree, GL or windowing is looked for.
find_package(arlight 0.1 REQUIRED COMPONENTS sh)
add_executable(irradiance irradiance.cpp)
target_link_libraries(irradiance PRIVATE arlight::sh)

# The renderer (OpenGL 4.5 through EGL, no display).
find_package(arlight 0.1 REQUIRED COMPONENTS render gpu)
add_executable(render_scene render_scene.cpp)
target_link_libraries(render_scene PRIVATE arlight::render arlight::gpu)
