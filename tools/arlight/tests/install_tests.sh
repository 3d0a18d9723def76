#!/usr/bin/env bash
# The package: installs the build into a temporary prefix, builds examples/ against it with
# find_package(arlight) and with pkg-config, runs them, and runs the installed arlight binary from
# elsewhere (its assets found beside it, not at the source tree).
set -u
BUILD=$(realpath "$1")
SOURCE=$(realpath "$2")
OUT=$(realpath -m "$3")
rm -rf "$OUT" && mkdir -p "$OUT"
PREFIX="$OUT/prefix"
failures=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; failures=$((failures + 1)); }

if cmake --install "$BUILD" --prefix "$PREFIX" >"$OUT/install.log" 2>&1; then pass "cmake --install"; else
    fail "cmake --install: $(tail -3 "$OUT/install.log")"; echo "1 install test(s) failed"; exit 1; fi
for f in bin/arlight lib/libarlight_core.a lib/libarlight_render.a include/arlight/render/Renderer.h \
    lib/cmake/arlight/arlightConfig.cmake lib/pkgconfig/arlight.pc share/arlight/scenes/demo.json; do
    if [ -e "$PREFIX/$f" ]; then pass "installed $f"; else fail "installed $f"; fi
done
if find "$PREFIX/include" -name '*.h' | xargs grep -l 'epoxy/\|GL/gl' | grep -v '/gpu/'; then
    fail "a public header outside gpu/ includes GL"; else pass "no GL in the lighting headers"; fi

# CMake: find_package(arlight COMPONENTS ...) from a fresh project.
if cmake -S "$SOURCE/examples" -B "$OUT/examples" -G Ninja -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_BUILD_TYPE=Release \
    >"$OUT/examples.log" 2>&1 && cmake --build "$OUT/examples" >>"$OUT/examples.log" 2>&1; then
    pass "examples build with find_package(arlight)"; else fail "examples build: $(grep -m5 -i error "$OUT/examples.log")"; fi
if "$OUT/examples/irradiance" "$PREFIX/share/arlight/hdri/studio.exr" | grep -q "^E(0, 1, 0) = "; then
    pass "irradiance example runs"; else fail "irradiance example runs"; fi
if "$OUT/examples/render_scene" "$PREFIX/share/arlight/scenes/demo.json" "$OUT/example.png" 96 54 >/dev/null \
    && [ -s "$OUT/example.png" ]; then pass "render_scene example runs"; else fail "render_scene example runs"; fi
# The CPU component alone looks for none of the heavy dependencies.
cmake -S "$SOURCE/examples" -B "$OUT/probe" -DCMAKE_PREFIX_PATH="$PREFIX" --trace-expand >"$OUT/trace.log" 2>&1 || true
if sed -n '1,/COMPONENTS render gpu/p' "$OUT/trace.log" | grep -q 'find_dependency(OpenCV\|find_dependency(embree\|IMPORTED_TARGET egl'; then
    fail "find_package(arlight COMPONENTS sh) looked for OpenCV, Embree or EGL"; else pass "sh needs no OpenCV, Embree or EGL"; fi
# A component that does not exist is a clear failure.
mkdir -p "$OUT/bad"
printf 'cmake_minimum_required(VERSION 3.25)\nproject(p CXX)\nfind_package(arlight REQUIRED COMPONENTS nothing)\n' >"$OUT/bad/CMakeLists.txt"
if cmake -S "$OUT/bad" -B "$OUT/bad/build" -DCMAKE_PREFIX_PATH="$PREFIX" 2>&1 | grep -q "no component 'nothing'"; then
    pass "an unknown component is named"; else fail "an unknown component is named"; fi

# pkg-config, static link, by hand.
if PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig" g++ -std=c++20 "$SOURCE/examples/irradiance.cpp" -o "$OUT/irradiance-pc" \
    $(PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig" pkg-config --static --cflags --libs arlight) >"$OUT/pc.log" 2>&1 \
    && "$OUT/irradiance-pc" "$PREFIX/share/arlight/hdri/studio.exr" | grep -q "^E(1, 0, 0) = "; then
    pass "pkg-config build"; else fail "pkg-config build: $(head -c 600 "$OUT/pc.log")"; fi

if PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig" g++ -std=c++20 "$SOURCE/examples/render_scene.cpp" -o "$OUT/render-pc" \
    $(PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig" pkg-config --static --cflags --libs arlight) >"$OUT/pc-render.log" 2>&1 \
    && "$OUT/render-pc" "$PREFIX/share/arlight/scenes/demo.json" "$OUT/example-pc.png" 64 36 >/dev/null 2>&1 \
    && [ -s "$OUT/example-pc.png" ]; then
    pass "pkg-config build of the renderer"; else fail "pkg-config build of the renderer: $(head -c 600 "$OUT/pc-render.log")"; fi

# The installed binary, run from elsewhere, finds its own assets (the demo scene and its files).
if (cd "$OUT" && env -u ARLIGHT_ASSET_DIR "$PREFIX/bin/arlight" render --width 64 --height 36 -o "$OUT/installed.png" >/dev/null 2>&1) \
    && [ -s "$OUT/installed.png" ]; then pass "installed arlight renders the demo"; else fail "installed arlight renders the demo"; fi
if ARLIGHT_ASSET_DIR="$OUT/nowhere" "$PREFIX/bin/arlight" render -o "$OUT/x.png" 2>&1 | grep -q "ARLIGHT_ASSET_DIR names no asset folder"; then
    pass "a wrong ARLIGHT_ASSET_DIR is named"; else fail "a wrong ARLIGHT_ASSET_DIR is named"; fi

if [ $failures -ne 0 ]; then echo "$failures install test(s) failed"; exit 1; fi
echo "all install tests passed"
