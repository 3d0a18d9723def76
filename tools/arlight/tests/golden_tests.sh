#!/usr/bin/env bash
# Golden images: every shipped demo scene and a few feature scenes rendered small through the command

# values, printed for each). A failure writes the new picture and a difference picture (10x) beside it.
#   ARLIGHT_UPDATE_GOLDEN=1 ctest -R golden_tests    rewrites the golden pictures instead of comparing.
set -u
ARLIGHT=$1
ASSETS=$2
GOLDEN=$3
OUT=$4
CORPUS=$5  # glTF files made by Blender, one material feature each (scripts/blender/material-corpus.py)
MIN_PSNR=${ARLIGHT_GOLDEN_MIN_PSNR:-50}
rm -rf "$OUT" && mkdir -p "$OUT"
failures=0
# Every shader stage the renders build is written here as compiled, for glslangValidator at the end.
export ARLIGHT_SHADER_DUMP="$OUT/shaders"
small=(--width 320 --height 180)

# check NAME FILE: compares OUT/FILE with GOLDEN/FILE (or copies it there in update mode).
check() {
    local name=$1 file=$2
    if [ "${ARLIGHT_UPDATE_GOLDEN:-0}" = 1 ]; then
        cp "$OUT/$file" "$GOLDEN/$file" && echo "updated $name ($file)"
        return
    fi
    if [ ! -f "$GOLDEN/$file" ]; then
        echo "FAIL $name: no golden picture $GOLDEN/$file (run with ARLIGHT_UPDATE_GOLDEN=1)"
        failures=$((failures + 1))
        return
    fi
    local report
    if report=$("$ARLIGHT" diff "$GOLDEN/$file" "$OUT/$file" --min-psnr "$MIN_PSNR" -o "$OUT/${file%.*}-diff.png" 2>&1); then
        echo "ok   $name: $(head -1 <<<"$report")"
        rm -f "$OUT/${file%.*}-diff.png"
    else
        echo "FAIL $name: $report (new picture $OUT/$file, difference $OUT/${file%.*}-diff.png)"
        failures=$((failures + 1))
    fi
}

# render NAME ARGS...: renders OUT/NAME.png and checks it. With MSAA, whatever the renderer (what they hold
# is the shading; output.antialias auto would pick FXAA on llvmpipe and MSAA on a GPU): demo-fxaa holds
# the FXAA path.
render() {
    local name=$1
    shift
    local err aa=(--antialias msaa)
    [[ " $* " == *" --antialias "* ]] && aa=()
    if ! err=$("$ARLIGHT" render "${aa[@]}" "$@" -o "$OUT/$name.png" 2>&1 >/dev/null); then
        echo "FAIL $name: render failed: $err"
        failures=$((failures + 1))
        return
    fi
    check "$name" "$name.png"
}

# The shipped demo scenes.
render demo --demo demo "${small[@]}"
render demo-fxaa --demo demo --antialias fxaa "${small[@]}"
render shadows --demo shadows "${small[@]}"
render dazzle --demo dazzle "${small[@]}"
render twist --demo twist --frames 1 "${small[@]}"
render ar-table "$ASSETS/scenes/ar-table.json" "${small[@]}"
# The AR demo at its plate's size, with the compositor's passes.
render ar --demo ar --passes "$OUT"
for layer in object shadow; do
    [ -f "$OUT/$layer.exr" ] && mv "$OUT/$layer.exr" "$OUT/ar-$layer.exr"
    if [ -f "$OUT/ar-$layer.exr" ]; then check "ar pass $layer" "ar-$layer.exr"; else
        echo "FAIL ar pass $layer: not written"; failures=$((failures + 1)); fi
done
# The default render (no scene): the street AR demo, at its plate's size.
render street
# Features, one at a time, on the IBL demo.
render ao-off --demo demo --ao off "${small[@]}"
render ao-gpu-tree --demo demo --ao-rays off --ao-device gpu --ao-method tree --ao-passes 2 "${small[@]}"
render ao-cpu-pairs --demo demo --ao-rays off --ao-device cpu --ao-method pairs --ao-passes 3 "${small[@]}"
render post-off --demo demo --post off "${small[@]}"
render bloom-paper --demo demo --post on --bloom paper "${small[@]}"
render bloom-modern --demo demo --post on --bloom modern --operator aces "${small[@]}"
render glare-snow --demo demo --post on --glare snow --key auto --white auto "${small[@]}"
render glare-sunny --demo demo --post on --glare sunny --operator neutral "${small[@]}"
render lights-studio --demo demo --env "$ASSETS/hdri/studio.exr" --lights auto --shadows 4 --ground on "${small[@]}"
render lights-off --demo shadows --lights off "${small[@]}"
# The glTF material corpus: each feature on its own sphere, the file's own materials and size.
for feature in base normal occlusion emissive mask blend all; do
    render "gltf-$feature" --demo demo --model "$CORPUS/$feature.glb" --env "$ASSETS/hdri/sunset.exr" --orbit 30,15,0 \
        --width 160 --height 160
done

# The EGL device platform (an NVIDIA machine's path; Mesa offers a software device) draws the same demo.
if ARLIGHT_EGL_PLATFORM=device "$ARLIGHT" render --antialias msaa --demo demo "${small[@]}" -o "$OUT/demo-device.png" >/dev/null 2>&1 \
    && report=$("$ARLIGHT" diff "$GOLDEN/demo.png" "$OUT/demo-device.png" --min-psnr "$MIN_PSNR" 2>&1); then
    echo "ok   demo on the EGL device platform: $report"
elif [ "${ARLIGHT_UPDATE_GOLDEN:-0}" != 1 ]; then
    echo "FAIL demo on the EGL device platform: ${report:-render failed}"
    failures=$((failures + 1))
fi

# Portability: every stage the renders compiled (each variant, as the GL driver saw it) also compiles
# under glslangValidator, which is stricter than Mesa's compiler.
stages=0
for f in "$ARLIGHT_SHADER_DUMP"/*; do
    stages=$((stages + 1))
    if ! report=$(glslangValidator "$f" 2>&1); then
        echo "FAIL glslangValidator $(basename "$f"): $(grep -m3 'ERROR' <<<"$report" | tr '\n' ' ')"
        failures=$((failures + 1))
    fi
done
if [ $stages -lt 20 ]; then echo "FAIL only $stages shader stages were dumped"; failures=$((failures + 1)); fi
echo "glslangValidator: $stages shader stages checked"

if [ $failures -ne 0 ]; then
    echo "$failures golden check(s) failed (ARLIGHT_UPDATE_GOLDEN=1 rewrites the pictures after a deliberate change)"
    exit 1
fi
echo "all golden images match (PSNR >= $MIN_PSNR dB)"
