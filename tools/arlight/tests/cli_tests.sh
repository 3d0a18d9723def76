#!/usr/bin/env bash
# End-to-end tests of the arlight command line: the shipped assets, and malformed input that must give
# a one-line error naming the file, a non-zero exit, no crash and no output file left behind.
set -u
ARLIGHT=$1
ASSETS=$2
OUT=$3
rm -rf "$OUT" && mkdir -p "$OUT"
failures=0

pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; failures=$((failures + 1)); }

# expect_error NAME OUTPUT_FILE FRAGMENT -- command...
expect_error() {
    local name=$1 outfile=$2 fragment=$3
    shift 4
    local err rc
    err=$("$@" 2>&1 >/dev/null)
    rc=$?
    if [ $rc -eq 0 ]; then fail "$name: exit 0"; return; fi
    if [ $rc -ge 128 ]; then fail "$name: crashed (exit $rc)"; return; fi
    if ! grep -q -- "$fragment" <<<"$err"; then fail "$name: message lacks '$fragment': $err"; return; fi
    if [ "$(grep -v '^arlight: warning:\|^arlight: rendering\|^arlight: the picture is composited' <<<"$err" | grep -c '^arlight: ')" -ne 1 ]; then fail "$name: not exactly one error line: $err"; return; fi
    if [ -n "$outfile" ] && ls "$outfile"* >/dev/null 2>&1; then fail "$name: left $(ls "$outfile"*)"; return; fi
    local partial
    partial="$(dirname "$outfile")/.$(basename "${outfile%.*}")"
    if [ -n "$outfile" ] && ls "$partial"* >/dev/null 2>&1; then fail "$name: left $(ls "$partial"*)"; return; fi
    pass "$name"
}

# The demo and the main subcommands on the shipped assets.
if "$ARLIGHT" render --demo demo -o "$OUT/demo.png" --width 320 --height 180 >"$OUT/render.txt" 2>/dev/null && [ -s "$OUT/demo.png" ] \
    && grep -q "demo.png" "$OUT/render.txt"; then pass "render demo to PNG"; else fail "render demo to PNG"; fi
if "$ARLIGHT" render --demo demo -o "$OUT/demo.exr" --width 64 --height 48 >/dev/null 2>&1 && [ -s "$OUT/demo.exr" ]; then pass "render to EXR"; else fail "render to EXR"; fi
if "$ARLIGHT" sh "$ASSETS/hdri/studio.exr" --json 2>/dev/null | grep -q '"method": "exact"'; then pass "sh exact"; else fail "sh exact"; fi
if "$ARLIGHT" sh "$ASSETS/hdri/studio.exr" --samples 32 --window auto 2>/dev/null | grep -q '"samples": 1024'; then pass "sh uniform"; else fail "sh uniform"; fi
if "$ARLIGHT" sh "$ASSETS/hdri/studio.exr" 2>/dev/null | grep -q '"residual"'; then pass "sh reports the residual"; else fail "sh reports the residual"; fi
if "$ARLIGHT" probe lights "$ASSETS/hdri/studio.exr" --json 2>/dev/null | grep -q '"solid_angle_sr"'; then pass "probe lights"; else fail "probe lights"; fi
echo '[[0, 1, 0], [1, 0, 0], [0, 0, -2]]' >"$OUT/normals.json"
if [ "$("$ARLIGHT" probe irradiance "$ASSETS/hdri/park.exr" --normals "$OUT/normals.json" 2>/dev/null | grep -o '\],\[' | wc -l)" -eq 2 ]; then
    pass "probe irradiance: one RGB per normal"; else fail "probe irradiance: one RGB per normal"; fi
expect_error "probe convert: a cross beyond the pixel budget" "$OUT/huge-cross.exr" "huge-cross.exr: environment conversion: a hcross map of 65536x49152 is beyond the pixel budget" -- "$ARLIGHT" probe convert "$ASSETS/hdri/apartment.exr" "$OUT/huge-cross.exr" --to cross --size 16384
echo '[[0, 1, 0], [1, 0]]' >"$OUT/short.json"
echo '[[0, 1, 0],' >"$OUT/broken.json"
if "$ARLIGHT" probe convert "$ASSETS/hdri/apartment.exr" "$OUT/cross.exr" --to cross --size 32 >/dev/null 2>&1 \
    && "$ARLIGHT" probe convert "$OUT/cross.exr" "$OUT/ball.hdr" --to mirrorball --size 64 >/dev/null 2>&1 \
    && "$ARLIGHT" probe convert "$OUT/ball.hdr" "$OUT/back.exr" --to latlong --size 128 >/dev/null 2>&1 \
    && "$ARLIGHT" probe convert "$OUT/cross.exr" "$OUT/face_{face}.exr" --to cross >/dev/null 2>&1 \
    && [ -s "$OUT/back.exr" ] && [ -s "$OUT/face_pz.exr" ]; then pass "probe convert chain"; else fail "probe convert chain"; fi
cp "$OUT/cross.exr" "$OUT/inplace.exr"
if "$ARLIGHT" probe convert "$OUT/inplace.exr" "$OUT/inplace.exr" --to latlong --size 64 >/dev/null 2>&1 \
    && "$ARLIGHT" sh "$OUT/inplace.exr" --json 2>/dev/null | grep -q '"samples": 2048'; then
    pass "probe convert: in place (the conversion that may overwrite its input)"; else fail "probe convert: in place"; fi
# Ambient occlusion: the JSON array, the object with a comparison against Embree, PLY/OBJ outputs, and a
# rendered sequence of a deforming mesh.
if "$ARLIGHT" ao "$ASSETS/models/bunny.obj" 2>/dev/null | python3 -c "
import json, sys
a = json.load(sys.stdin)
assert len(a) == 2826 and all(0 <= v <= 1 for v in a) and min(a) < 0.6, (len(a), min(a))" 2>/dev/null; then
    pass "ao JSON array"; else fail "ao JSON array"; fi
if "$ARLIGHT" ao "$ASSETS/models/bunny.obj" --method pairs --passes 3 --shadow disc --compare raytrace --json 2>/dev/null | python3 -c "
import json, sys
j = json.load(sys.stdin)
assert j['passes'] == 3 and j['compare']['meanAbsError'] < 0.05 and j['compare']['referenceMaxStandardError'] <= 0.005, j['compare']" 2>/dev/null; then
    pass "ao compare raytrace"; else fail "ao compare raytrace"; fi
if "$ARLIGHT" ao "$ASSETS/models/bunny.obj" --gpu -o "$OUT/bunny_ao.ply" >/dev/null 2>&1 && head -c 3 "$OUT/bunny_ao.ply" | grep -q ply     && "$ARLIGHT" ao "$ASSETS/models/suzanne.obj" --method raytrace --rays 64 -o "$OUT/suzanne_ao.obj" >/dev/null 2>&1     && [ "$(grep -c '^v ' "$OUT/suzanne_ao.obj")" -eq 7503 ]; then pass "ao PLY and OBJ output"; else fail "ao PLY and OBJ output"; fi
# The values come in the file's own vertex order: the i-th is the i-th `v` line's (Suzanne's faces use
# them in another order than the file lists them), as the written OBJ's vertex colour at that position
# says; with -o, --json still prints its object on standard output.
if "$ARLIGHT" ao "$ASSETS/models/suzanne.obj" --method raytrace --rays 64 -o "$OUT/suzanne_ao2.obj" --json \
    2>/dev/null >"$OUT/suzanne_ao.json" && python3 - "$ASSETS/models/suzanne.obj" "$OUT/suzanne_ao2.obj" "$OUT/suzanne_ao.json" <<'PY'
import json, sys
def verts(path):
    return [l.split()[1:] for l in open(path) if l.startswith("v ")]
key = lambda v: tuple(round(float(c), 4) for c in v[:3])
written = {key(v): float(v[3]) for v in verts(sys.argv[2])}
j = json.load(open(sys.argv[3]))
values = j["accessibility"]
src = verts(sys.argv[1])
assert j["order"] == "file" and j["output"].endswith("suzanne_ao2.obj") and len(values) == len(src) == 7503
assert all(abs(values[i] - written[key(v)]) < 2e-6 for i, v in enumerate(src))
assert any(abs(values[i] - values[i + 1]) > 1e-3 for i in range(len(values) - 1))
PY
then pass "ao values in the file's vertex order"; else fail "ao values in the file's vertex order"; fi
cat >"$OUT/twist.json" <<JSON
{"environment": {"file": "$ASSETS/hdri/apartment.exr"}, "model": {"file": "$ASSETS/models/suzanne.obj"},
 "material": {"preset": "diffuse"}, "ao": {"method": "tree", "passes": 2, "device": "gpu"},
 "animation": {"deform": "twist", "amount": 60, "period": 1, "fps": 4}, "output": {"width": 64, "height": 48}}
JSON
if "$ARLIGHT" render "$OUT/twist.json" --frames 3 -o "$OUT/seq.png" >/dev/null 2>&1 && [ -s "$OUT/seq_0000.png" ] && [ -s "$OUT/seq_0002.png" ] \
    && ! cmp -s "$OUT/seq_0000.png" "$OUT/seq_0001.png"; then pass "render a deforming sequence"; else fail "render a deforming sequence"; fi
if "$ARLIGHT" render --demo demo --ao off --width 64 --height 48 -o "$OUT/aooff.png" >/dev/null 2>&1 \
    && "$ARLIGHT" render --demo demo --ao-device cpu --ao-method pairs --ao-passes 1 --width 64 --height 48 -o "$OUT/aocpu.png" >/dev/null 2>&1 \
    && ! cmp -s "$OUT/aooff.png" "$OUT/aocpu.png"; then pass "render AO flags"; else fail "render AO flags"; fi

# The post chain on HDR images.
if "$ARLIGHT" tonemap "$ASSETS/hdri/park.exr" -o "$OUT/park.png" --bloom paper --glare sunny >/dev/null 2>&1 && [ -s "$OUT/park.png" ] \
    && "$ARLIGHT" tonemap "$ASSETS/hdri/studio.exr" -o "$OUT/studio.exr" --operator aces --key auto --white auto --bloom modern >/dev/null 2>&1 \
    && "$ARLIGHT" tonemap "$ASSETS/hdri/apartment.exr" -o "$OUT/apartment.png" --operator neutral --exposure -1 --samples 64 >/dev/null 2>&1 \
    && [ -s "$OUT/studio.exr" ] && [ -s "$OUT/apartment.png" ]; then pass "tonemap"; else fail "tonemap"; fi
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n' >"$OUT/black.hdr"
head -c 16 /dev/zero >>"$OUT/black.hdr"
if "$ARLIGHT" tonemap "$OUT/black.hdr" -o "$OUT/black.png" --key auto --white auto --bloom modern --glare cross >/dev/null 2>&1 \
    && [ -s "$OUT/black.png" ]; then pass "tonemap an all-black image"; else fail "tonemap an all-black image"; fi

for cmd in "" render sh probe "probe convert" bench ao tonemap; do
    # shellcheck disable=SC2086
    if "$ARLIGHT" $cmd --help 2>&1 | grep -q -i "usage"; then pass "help: $cmd"; else fail "help: $cmd"; fi
done

# Malformed input.
printf 'not an exr' >"$OUT/garbage.exr"
head -c 40000 "$ASSETS/hdri/studio.exr" >"$OUT/truncated.exr"
cp "$OUT/demo.png" "$OUT/renamed.exr" 2>/dev/null || printf '\x89PNG\r\n\x1a\n' >"$OUT/renamed.exr"
: >"$OUT/empty.obj"
printf 'v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n' >"$OUT/nan.obj"
cat >"$OUT/nobuffer.gltf" <<'GLTF'
{"asset": {"version": "2.0"}, "buffers": [{"uri": "missing.bin", "byteLength": 36}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}
GLTF
printf '{"camera": {"fovv": 30}}' >"$OUT/badkey.json"
printf '{"ao": {"method": "octree"}}' >"$OUT/badao.json"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n' >"$OUT/badindex.obj"
printf '{"output": {"width": "wide"}}' >"$OUT/badvalue.json"

expect_error "missing environment" "$OUT/o1.png" "no such file" -- "$ARLIGHT" render --demo demo --env "$OUT/nothere.exr" -o "$OUT/o1.png"
expect_error "garbage EXR" "$OUT/o2.png" "garbage.exr" -- "$ARLIGHT" render --demo demo --env "$OUT/garbage.exr" -o "$OUT/o2.png"
expect_error "truncated EXR" "$OUT/o3.png" "truncated.exr: cannot read OpenEXR" -- "$ARLIGHT" render --demo demo --env "$OUT/truncated.exr" -o "$OUT/o3.png"
expect_error "PNG renamed .exr" "$OUT/o4.png" "its content is PNG" -- "$ARLIGHT" render --demo demo --env "$OUT/renamed.exr" -o "$OUT/o4.png"
expect_error "zero-byte OBJ" "$OUT/o5.png" "empty.obj: empty file" -- "$ARLIGHT" render --demo demo --model "$OUT/empty.obj" -o "$OUT/o5.png"
expect_error "OBJ with NaN" "$OUT/o6.png" "nan.obj: line 2" -- "$ARLIGHT" render --demo demo --model "$OUT/nan.obj" -o "$OUT/o6.png"
expect_error "glTF without buffer" "$OUT/o7.png" "nobuffer.gltf" -- "$ARLIGHT" render --demo demo --model "$OUT/nobuffer.gltf" -o "$OUT/o7.png"
expect_error "zero size" "$OUT/o8.png" "width" -- "$ARLIGHT" render --demo demo --width 0 --height 0 -o "$OUT/o8.png"
expect_error "huge size" "$OUT/o9.png" "width" -- "$ARLIGHT" render --demo demo --width 1000000 --height 1000000 -o "$OUT/o9.png"
expect_error "unknown scene key" "$OUT/o10.png" "badkey.json: unknown key 'camera.fovv'" -- "$ARLIGHT" render "$OUT/badkey.json" -o "$OUT/o10.png"
expect_error "wrong scene value" "$OUT/o11.png" "badvalue.json: key 'output.width' must be an integer" -- "$ARLIGHT" render "$OUT/badvalue.json" -o "$OUT/o11.png"
expect_error "missing scene" "$OUT/o12.png" "nothere.json: no such file" -- "$ARLIGHT" render "$OUT/nothere.json" -o "$OUT/o12.png"
expect_error "bad output type" "$OUT/o13.bmp" "o13.bmp" -- "$ARLIGHT" render --demo demo -o "$OUT/o13.bmp"
expect_error "sh on missing file" "" "nothere.hdr: no such file" -- "$ARLIGHT" sh "$OUT/nothere.hdr"
expect_error "convert to unknown" "$OUT/o14.exr" "unknown projection" -- "$ARLIGHT" probe convert "$ASSETS/hdri/park.exr" "$OUT/o14.exr" --to sphere
expect_error "ao on missing mesh" "" "nothere.obj: no such file" -- "$ARLIGHT" ao "$OUT/nothere.obj"
expect_error "ao on empty OBJ" "$OUT/o15.ply" "empty.obj: empty file" -- "$ARLIGHT" ao "$OUT/empty.obj" -o "$OUT/o15.ply"
expect_error "ao on bad index" "$OUT/o16.ply" "badindex.obj" -- "$ARLIGHT" ao "$OUT/badindex.obj" -o "$OUT/o16.ply"
expect_error "ao bad output type" "$OUT/o17.stl" "o17.stl" -- "$ARLIGHT" ao "$ASSETS/models/bunny.obj" -o "$OUT/o17.stl"
expect_error "ao bad passes" "" "passes" -- "$ARLIGHT" ao "$ASSETS/models/bunny.obj" --passes 4
expect_error "bad ao scene key" "$OUT/o18.png" "badao.json: key 'ao.method' must be one of pairs, tree" -- "$ARLIGHT" render "$OUT/badao.json" -o "$OUT/o18.png"
expect_error "tonemap LDR input" "$OUT/o19.png" "needs an HDR image" -- "$ARLIGHT" tonemap "$OUT/demo.png" -o "$OUT/o19.png"
expect_error "tonemap corrupt EXR" "$OUT/o20.png" "garbage.exr" -- "$ARLIGHT" tonemap "$OUT/garbage.exr" -o "$OUT/o20.png"
expect_error "tonemap bad key" "$OUT/o21.png" "--key" -- "$ARLIGHT" tonemap "$ASSETS/hdri/park.exr" -o "$OUT/o21.png" --key -3
expect_error "output folder missing" "" "does not exist" -- "$ARLIGHT" render --demo demo -o "$OUT/no/such/dir/x.png" --width 16 --height 16
expect_error "probe irradiance: a normal of two numbers" "" "short.json: entry 1" -- "$ARLIGHT" probe irradiance "$ASSETS/hdri/park.exr" --normals "$OUT/short.json"
expect_error "probe irradiance: truncated JSON" "" "broken.json: not valid JSON" -- "$ARLIGHT" probe irradiance "$ASSETS/hdri/park.exr" --normals "$OUT/broken.json"
expect_error "probe irradiance: missing normals file" "" "nothere.json: cannot open" -- "$ARLIGHT" probe irradiance "$ASSETS/hdri/park.exr" --normals "$OUT/nothere.json"
if "$ARLIGHT" render "$ASSETS/scenes/shadows.json" --width 96 --height 54 -o "$OUT/shadows.png" >/dev/null 2>&1 && [ -s "$OUT/shadows.png" ] \
    && "$ARLIGHT" render --demo demo --ground on --shadows 1 --width 64 --height 36 -o "$OUT/ground.exr" >/dev/null 2>&1 && [ -s "$OUT/ground.exr" ]; then
    pass "render with shadows on a ground"; else fail "render with shadows on a ground"; fi
echo '{"ground": {"size": -2}}' >"$OUT/badground.json"
expect_error "bad ground scene key" "$OUT/o22.png" "badground.json: key 'ground.size' must be between 0" -- "$ARLIGHT" render "$OUT/badground.json" -o "$OUT/o22.png"
expect_error "render: bad --shadows" "$OUT/o23.png" "--shadows" -- "$ARLIGHT" render --demo demo --shadows 5 -o "$OUT/o23.png"
# Brackets: five exposures of a shipped probe (linear tone curve, manual EV), merged back, the response saved
# and reused.
for ev in -4 -2 0 2 4; do "$ARLIGHT" tonemap "$ASSETS/hdri/apartment.exr" -o "$OUT/bracket$ev.png" --operator linear --exposure $ev >/dev/null 2>&1; done
if "$ARLIGHT" probe merge "$OUT"/bracket-4.png "$OUT"/bracket-2.png "$OUT"/bracket0.png "$OUT"/bracket2.png "$OUT"/bracket4.png \
        --times 0.0625 0.25 1 4 16 --align --save-response "$OUT/response.json" -o "$OUT/merged.exr" >/dev/null 2>&1 \
    && "$ARLIGHT" probe merge "$OUT"/bracket0.png "$OUT"/bracket2.png --times 1 4 --response "$OUT/response.json" -o "$OUT/merged2.hdr" >/dev/null 2>&1 \
    && [ -s "$OUT/merged.exr" ] && [ -s "$OUT/merged2.hdr" ] && grep -q arlight-response "$OUT/response.json"; then
    pass "probe merge brackets"; else fail "probe merge brackets"; fi
expect_error "probe merge: no EXIF time" "$OUT/o24.exr" "bracket0.png: has no EXIF exposure time" -- "$ARLIGHT" probe merge "$OUT/bracket0.png" "$OUT/bracket2.png" -o "$OUT/o24.exr"
expect_error "probe merge: not an image" "$OUT/o25.exr" "normals.json: cannot be read as an image" -- "$ARLIGHT" probe merge "$OUT/normals.json" "$OUT/bracket2.png" --times 1 2 -o "$OUT/o25.exr"
expect_error "probe merge: sizes differ" "$OUT/o26.exr" "is 320x180, the first image is 512x256" -- "$ARLIGHT" probe merge "$OUT/bracket0.png" "$OUT/demo.png" --times 1 2 -o "$OUT/o26.exr"
expect_error "probe merge: bad response file" "$OUT/o27.exr" "normals.json: is not an arlight response curve" -- "$ARLIGHT" probe merge "$OUT/bracket0.png" "$OUT/bracket2.png" --times 1 4 --response "$OUT/normals.json" -o "$OUT/o27.exr"
# Mirror balls: a probe made into a ball photograph and unwrapped back, given and detected, one and two balls.
if "$ARLIGHT" probe convert "$ASSETS/hdri/studio.exr" "$OUT/ball.exr" --to mirrorball --size 200 >/dev/null 2>&1 \
    && "$ARLIGHT" probe unwrap "$OUT/ball.exr" --circle 100,100,100 -o "$OUT/unwrapped.exr" >/dev/null 2>&1 \
    && "$ARLIGHT" probe unwrap "$OUT/ball.exr" "$OUT/ball.exr" --detect --yaw 0 90 --to cross -o "$OUT/unwrapped-cross.exr" >/dev/null 2>&1 \
    && [ -s "$OUT/unwrapped.exr" ] && [ -s "$OUT/unwrapped-cross.exr" ] && "$ARLIGHT" sh "$OUT/unwrapped.exr" >/dev/null 2>&1; then
    pass "probe unwrap"; else fail "probe unwrap"; fi
expect_error "probe unwrap: circle outside" "$OUT/o28.exr" "ball.exr: the ball's circle (centre 150.00, 100.00, radius 100.00) leaves the 200x200 image" -- "$ARLIGHT" probe unwrap "$OUT/ball.exr" --circle 150,100,100 -o "$OUT/o28.exr"
expect_error "probe unwrap: bad circle text" "$OUT/o29.exr" "expected CX,CY,R" -- "$ARLIGHT" probe unwrap "$OUT/ball.exr" --circle 100,100 -o "$OUT/o29.exr"
expect_error "probe unwrap: circle and detect" "$OUT/o30.exr" "--circle or --detect" -- "$ARLIGHT" probe unwrap "$OUT/ball.exr" -o "$OUT/o30.exr"
# Baked maps and ARCore's SH: the folder's files, and an environment made from ARCore's 27 numbers.
if "$ARLIGHT" probe bake "$ASSETS/hdri/studio.exr" -o "$OUT/baked" --size 32 --levels 4 --samples 16 >/dev/null 2>&1 \
    && [ -s "$OUT/baked/irradiance.exr" ] && [ -s "$OUT/baked/specular_3_nz.exr" ] && [ ! -e "$OUT/baked.partial" ] \
    && python3 -c "import json; j = json.load(open('$OUT/baked/probe.json')); assert len(j['sh']['arcore']) == 27 and len(j['specular']['levels']) == 4" 2>/dev/null \
    && "$ARLIGHT" sh "$ASSETS/hdri/studio.exr" >"$OUT/studio-sh.json" 2>/dev/null \
    && "$ARLIGHT" probe from-arcore "$OUT/studio-sh.json" -o "$OUT/from-arcore.exr" >/dev/null 2>&1 && [ -s "$OUT/from-arcore.exr" ]; then
    pass "probe bake and from-arcore"; else fail "probe bake and from-arcore"; fi
echo '[1, 2, 3]' >"$OUT/short-sh.json"
expect_error "probe from-arcore: 3 numbers" "$OUT/o31.exr" "short-sh.json: ARCore spherical harmonics need 27 numbers" -- "$ARLIGHT" probe from-arcore "$OUT/short-sh.json" -o "$OUT/o31.exr"
expect_error "probe bake: onto a file" "" "normals.json: exists and is not a folder" -- "$ARLIGHT" probe bake "$ASSETS/hdri/studio.exr" -o "$OUT/normals.json"
expect_error "probe bake: size not a power of two" "$OUT/o32" "--size: must be a power of two" -- "$ARLIGHT" probe bake "$ASSETS/hdri/studio.exr" -o "$OUT/o32" --size 48
# A probe per frame: three files, three frames rendered with the SH smoothed over them.
mkdir -p "$OUT/seq"
for k in 000 001 002; do cp "$ASSETS/hdri/studio.exr" "$OUT/seq/probe_$k.exr"; done
cp "$ASSETS/hdri/apartment.exr" "$OUT/seq/probe_002.exr"
if "$ARLIGHT" render --demo demo --env-sequence "$OUT/seq/probe_%03d.exr" --smoothing 0.1 --width 48 --height 32 -o "$OUT/seq/frame.png" >/dev/null 2>&1 \
    && [ -s "$OUT/seq/frame_0000.png" ] && [ -s "$OUT/seq/frame_0002.png" ] && [ ! -e "$OUT/seq/frame_0003.png" ] \
    && ! cmp -s "$OUT/seq/frame_0001.png" "$OUT/seq/frame_0002.png"; then pass "render a probe sequence"; else fail "render a probe sequence"; fi
expect_error "render: missing probe sequence" "$OUT/seq/none.png" "no first frame" -- "$ARLIGHT" render --demo demo --env-sequence "$OUT/seq/none_%03d.exr" -o "$OUT/seq/none.png"
expect_error "render: missing ball video" "$OUT/o33.png" "nothere.avi: cannot open" -- "$ARLIGHT" render --demo demo --env-video "$OUT/nothere.avi" --ball 10,10,5 -o "$OUT/o33.png"
# AR: the shipped demo (the bunny on a table in a photograph), a plate with intrinsics, and bad input.
if "$ARLIGHT" render --demo ar -o "$OUT/ar.png" >/dev/null 2>&1 && [ -s "$OUT/ar.png" ] \
    && python3 -c "import struct; d = open('$OUT/ar.png', 'rb').read(24); assert struct.unpack('>II', d[16:24]) == (960, 540)" 2>/dev/null; then
    pass "render --demo ar at the plate's size"; else fail "render --demo ar at the plate's size"; fi
cat >"$OUT/cam.yml" <<YML
%YAML:1.0
---
image_width: 960
image_height: 540
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 651.9, 0., 479.5, 0., 651.9, 269.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.05, 0.01, 0., 0., 0. ]
YML
if "$ARLIGHT" render --demo ar --intrinsics "$OUT/cam.yml" -o "$OUT/ar-k.png" --passes "$OUT/layers" >/dev/null 2>&1 && [ -s "$OUT/ar-k.png" ] \
    && [ -s "$OUT/layers/object.exr" ] && [ -s "$OUT/layers/shadow.exr" ] && [ -s "$OUT/layers/depth.exr" ]; then
    pass "render AR with OpenCV intrinsics and passes"; else fail "render AR with OpenCV intrinsics and passes"; fi
if "$ARLIGHT" render --demo ar -o "$OUT/ar-l.png" --passes "$OUT/ar-layers.exr" --match auto >/dev/null 2>"$OUT/ar-l.txt" && [ -s "$OUT/ar-layers.exr" ] \
    && grep -q "the probe matched to the plate: intensity x" "$OUT/ar-l.txt" \
    && grep -aq object.A "$OUT/ar-layers.exr" && grep -aq shadow.R "$OUT/ar-layers.exr" && grep -aq depth.Z "$OUT/ar-layers.exr"; then
    pass "render AR passes as one multi-layer EXR, with the automatic match"; else fail "render AR passes as one multi-layer EXR, with the automatic match"; fi
sed 's/image_width: 960/image_width: 640/' "$OUT/cam.yml" >"$OUT/cam640.yml"
expect_error "render: intrinsics for another size" "$OUT/o34.png" "table.png: is 960x540 but the intrinsics" -- "$ARLIGHT" render --demo ar --intrinsics "$OUT/cam640.yml" -o "$OUT/o34.png"
expect_error "render: intrinsics without a plate" "$OUT/o35.png" "need a background plate" -- "$ARLIGHT" render --demo demo --intrinsics "$OUT/cam.yml" -o "$OUT/o35.png"
echo 'not: [yaml' >"$OUT/badcam.yml"
expect_error "render: malformed intrinsics" "$OUT/o36.png" "badcam.yml: " -- "$ARLIGHT" render --demo ar --intrinsics "$OUT/badcam.yml" -o "$OUT/o36.png"
expect_error "render: missing plate" "$OUT/o37.png" "noplate.jpg" -- "$ARLIGHT" render --background "$OUT/noplate.jpg" -o "$OUT/o37.png"
# Pose: a fronto-parallel 9x6 chessboard (40-pixel squares) half a metre from a 500-pixel-focal camera.
python3 - "$OUT" <<'PY'
import struct, sys, zlib
def png(path, w, h, pixel):
    rows = b"".join(b"\x00" + bytes(pixel(x, y) for x in range(w)) for y in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
def board(x, y):
    u, v = x - 320 + 200, y - 240 + 140  # 10 x 7 squares of 40 pixels centred in 640 x 480
    if not (0 <= u < 400 and 0 <= v < 280): return 230
    return 230 if (u // 40 + v // 40) % 2 else 20
png(sys.argv[1] + "/board.png", 640, 480, board)
png(sys.argv[1] + "/flat.png", 640, 480, lambda x, y: 128)
PY
cat >"$OUT/cam640x480.yml" <<YML
%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., 0., 1. ]
YML
if "$ARLIGHT" pose "$OUT/board.png" --intrinsics "$OUT/cam640x480.yml" --chessboard 9x6 --square 0.04 2>/dev/null | python3 -c "
import json, sys
j = json.load(sys.stdin)
assert j['points'] == 54 and j['reprojection_error_px'] < 0.5, j
assert abs(j['camera']['position'][1] - 0.5) < 0.01, j['camera']" 2>/dev/null; then pass "pose from a chessboard"; else fail "pose from a chessboard"; fi
# The pose found in the plate places the camera; the model stands on the board at its offset (the
# board's centre, which this fronto-parallel board has at the picture's centre); the corner toward the
# probe's low window light stays the plate (the other corners lie in the long shadow).
cat >"$OUT/onboard.json" <<JSON
{"environment": {"file": "$ASSETS/hdri/apartment.exr"},
 "model": {"file": "$ASSETS/models/bunny.obj", "scale": 0.12, "position": [0.16, 0, 0.10]},
 "material": {"preset": "glossy", "baseColor": [0.8, 0.3, 0.2]}}
JSON
echo "{\"environment\": {\"file\": \"$ASSETS/hdri/apartment.exr\"}}" >"$OUT/boardonly.json"
if "$ARLIGHT" render "$OUT/onboard.json" --background "$OUT/board.png" --intrinsics "$OUT/cam640x480.yml" --chessboard 9x6 --square 0.04 -o "$OUT/onboard.png" >/dev/null 2>&1 \
    && "$ARLIGHT" render "$OUT/boardonly.json" --background "$OUT/board.png" -o "$OUT/boardonly.png" >/dev/null 2>&1 \
    && [ "$(python3 "$(dirname "$0")/frames.py" pixeldiff "$OUT/onboard.png" "$OUT/boardonly.png" 320 240)" -gt 40 ] \
    && [ "$(python3 "$(dirname "$0")/frames.py" pixeldiff "$OUT/onboard.png" "$OUT/boardonly.png" 620 460)" -eq 0 ]; then
    pass "render: the pose from the plate puts the model on the board"; else fail "render: the pose from the plate puts the model on the board"; fi
# The one-line AR command: without a scene, --scale or --position, the model stands in the middle of the
# board at half its shorter side (7 squares of 4 cm: 0.14 m): the picture of those values given (to the
# float rounding of the computed ones), and another with another size.
onboard=(--model "$ASSETS/models/bunny.obj" --env "$ASSETS/hdri/apartment.exr" --background "$OUT/board.png"
    --intrinsics "$OUT/cam640x480.yml" --chessboard 9x6 --square 0.04)
if "$ARLIGHT" render "${onboard[@]}" -o "$OUT/oneline.png" >/dev/null 2>&1 \
    && "$ARLIGHT" render "${onboard[@]}" --scale 0.14 --position 0.16,0,0.10 -o "$OUT/oneline-explicit.png" >/dev/null 2>&1 \
    && "$ARLIGHT" render "${onboard[@]}" --scale 0.3 -o "$OUT/oneline-big.png" >/dev/null 2>&1 \
    && "$ARLIGHT" diff "$OUT/oneline.png" "$OUT/oneline-explicit.png" --min-psnr 60 >/dev/null \
    && [ "$(python3 "$(dirname "$0")/frames.py" pixeldiff "$OUT/oneline.png" "$OUT/boardonly.png" 320 240)" -gt 40 ] \
    && ! "$ARLIGHT" diff "$OUT/oneline.png" "$OUT/oneline-big.png" | grep -q '"psnr_db": "inf"'; then
    pass "render: the one-line AR command stands the model on the board's middle at half its size"
else fail "render: the one-line AR command stands the model on the board's middle at half its size"; fi
# --json: per frame the camera (0.5 m above the board's middle), the pose found (54 corners), the intensity
# match (measured and applied) and every file written, on standard output instead of the paths.
if "$ARLIGHT" render "${onboard[@]}" --match auto --passes "$OUT/jsonpasses" -o "$OUT/json.png" --json \
    2>/dev/null >"$OUT/render.json" && python3 - "$OUT/render.json" "$OUT" <<'PY'
import json, os, sys
j = json.load(open(sys.argv[1]))
f = j["frames"][0]
assert j["width"] == 640 and j["height"] == 480 and len(j["frames"]) == 1
assert all(abs(a - b) < 1e-3 for a, b in zip(f["camera"]["position"], [0.16, 0.5, 0.10])), f["camera"]
assert f["camera"]["intrinsics"]["fx"] == 500
assert f["pose"]["found"] and f["pose"]["points"] == 54 and f["pose"]["reprojectionErrorPx"] < 0.5
assert f["match"]["pixels"] > 0 and f["match"]["measured"] > 0 and f["match"]["applied"] > 0
out = set(f["outputs"])
want = {os.path.abspath(os.path.join(sys.argv[2], p)) for p in ["json.png", "jsonpasses/object.exr", "jsonpasses/shadow.exr", "jsonpasses/depth.exr"]}
assert want <= out, (want, out)
PY
then pass "render --json: camera, pose, match and outputs per frame"; else fail "render --json: camera, pose, match and outputs per frame"; fi
# The original camera, on OpenCV's own photographs with their own calibration (strong barrel distortion):
# with the model out of view the output is the photograph bit for bit; with it on the board, the picture
# has the photograph's geometry and colour (greyscale: saturation 0; far from the model the board's plane
# is within a code: the soft shadow of the room's bright window reaches there), and --plate-camera undistorted
# gives the undistorted picture instead.
CV="$(cd "$(dirname "$0")/data/opencv" && pwd)"
real=(--model "$ASSETS/models/bunny.obj" --env "$ASSETS/hdri/apartment.exr" --intrinsics "$CV/left_intrinsics.yml"
    --chessboard 9x6 --square 0.025)
if "$ARLIGHT" render "${real[@]}" --background "$CV/left12.jpg" --position 40,0,40 -o "$OUT/cv-none.png" >/dev/null 2>&1 \
    && "$ARLIGHT" diff "$CV/left12.jpg" "$OUT/cv-none.png" | grep -q '"psnr_db": "inf"' \
    && "$ARLIGHT" render "${real[@]}" --background "$CV/left12.jpg" --position 40,0,40 --plate-camera undistorted \
        -o "$OUT/cv-undistorted.png" >/dev/null 2>&1 \
    && ! "$ARLIGHT" diff "$CV/left12.jpg" "$OUT/cv-undistorted.png" --min-psnr 30 >/dev/null 2>&1; then
    pass "render: the original camera keeps the photograph's pixels bit for bit"
else fail "render: the original camera keeps the photograph's pixels bit for bit"; fi
# The composite on the GPU and on the CPU (its reference) give the same picture, within a code, on a real
# photograph through its lens, with its blur and noise; the log names the device.
if "$ARLIGHT" render "${real[@]}" --background "$CV/left12.jpg" --composite-device gpu -o "$OUT/cv-gpu.png" \
        2>"$OUT/cv-gpu.log" >/dev/null \
    && grep -q "composited over the plate on the GPU" "$OUT/cv-gpu.log" \
    && "$ARLIGHT" render "${real[@]}" --background "$CV/left12.jpg" --composite-device cpu -o "$OUT/cv-cpu.png" \
        2>"$OUT/cv-cpu.log" >/dev/null \
    && grep -q "composited over the plate on the CPU" "$OUT/cv-cpu.log" \
    && [ "$(python3 "$(dirname "$0")/frames.py" pixeldiff "$OUT/cv-gpu.png" "$OUT/cv-cpu.png" 330 200)" -le 1 ] \
    && "$ARLIGHT" diff "$OUT/cv-cpu.png" "$OUT/cv-gpu.png" --min-psnr 50 >/dev/null; then
    pass "render: the composite on the GPU and on the CPU agree on a real photograph"
else fail "render: the composite on the GPU and on the CPU agree on a real photograph"; fi
if "$ARLIGHT" render "${real[@]}" --background "$CV/left12.jpg" -o "$OUT/cv-bunny.png" --json 2>/dev/null >"$OUT/cv.json" \
    && [ "$(python3 "$(dirname "$0")/frames.py" pixeldiff "$OUT/cv-bunny.png" "$OUT/cv-none.png" 330 200)" -gt 20 ] \
    && [ "$(python3 "$(dirname "$0")/frames.py" pixeldiff "$OUT/cv-bunny.png" "$OUT/cv-none.png" 60 440)" -le 1 ] \
    && python3 - "$OUT/cv.json" <<'PY'
import json, sys
f = json.load(open(sys.argv[1]))["frames"][0]
assert f["lens"]["renderWidth"] > 640 and f["lens"]["renderHeight"] > 480, f["lens"]
assert f["look"]["saturation"] < 0.01, f["look"]
assert 0.3 < f["look"]["blurSigmaPx"] < 1.5, f["look"]
assert f["pose"]["found"] and f["pose"]["reprojectionErrorPx"] < 0.5, f["pose"]
PY
then pass "render: the one-line command on a real photograph (its lens, its grey, its blur)"
else fail "render: the one-line command on a real photograph (its lens, its grey, its blur)"; fi
expect_error "render: no board in the plate" "$OUT/o42.png" "flat.png: no 9x6 chessboard found" -- "$ARLIGHT" render "$OUT/onboard.json" --background "$OUT/flat.png" --intrinsics "$OUT/cam640x480.yml" --chessboard 9x6 --square 0.04 -o "$OUT/o42.png"
expect_error "render: a pose without intrinsics" "$OUT/o43.png" "needs its intrinsics" -- "$ARLIGHT" render "$OUT/onboard.json" --background "$OUT/board.png" --chessboard 9x6 --square 0.04 -o "$OUT/o43.png"
expect_error "render: --match auto without a plate" "$OUT/o44.png" "needs a background plate" -- "$ARLIGHT" render --demo demo --match auto -o "$OUT/o44.png"
expect_error "pose: no board" "" "flat.png: no 9x6 chessboard found" -- "$ARLIGHT" pose "$OUT/flat.png" --intrinsics "$OUT/cam640x480.yml" --chessboard 9x6 --square 0.04
expect_error "pose: no marker" "" "flat.png: no ArUco marker of DICT_4X4_50 found" -- "$ARLIGHT" pose "$OUT/flat.png" --intrinsics "$OUT/cam640x480.yml" --aruco DICT_4X4_50 --marker-length 0.1
expect_error "pose: picture of another size" "" "board.png: the picture is 640x480 but the calibration is for 960x540" -- "$ARLIGHT" pose "$OUT/board.png" --intrinsics "$OUT/cam.yml" --chessboard 9x6 --square 0.04
expect_error "pose: a ChArUco board beyond its dictionary" "" "--charuco 100000x100000: a board of 100000x100000 squares needs more markers than DICT_4X4_50 has (50)" -- "$ARLIGHT" pose "$OUT/board.png" --intrinsics "$OUT/cam640x480.yml" --charuco 100000x100000 --square 0.04 --marker-length 0.03
expect_error "pose: a chessboard beyond the corner bound" "" "--chessboard 100000x100000: at most 256 inner corners a side" -- "$ARLIGHT" pose "$OUT/board.png" --intrinsics "$OUT/cam640x480.yml" --chessboard 100000x100000 --square 0.04
expect_error "pose: no target" "" "give --chessboard" -- "$ARLIGHT" pose "$OUT/board.png" --intrinsics "$OUT/cam640x480.yml"
# Video round trip: a 30-frame plate video made by arlight (the twisting demo over its first quarter
# period, so every frame differs from the others; Motion JPEG), composited
# into an H.264 video (no model: the composite is the plate), read back as numbered frames: 30 frames,
# the same size, in the same order as the demo's own PNG frames (at 120 fps neighbouring frames differ by
# less than H.264's default quality keeps: CRF 8).
mkdir -p "$OUT/vid"
echo "{\"environment\": {\"file\": \"$ASSETS/hdri/park.exr\"}}" >"$OUT/vid/plate-only.json"
FRAMES="$(dirname "$0")/frames.py"
if "$ARLIGHT" render --demo twist --frames 30 --fps 120 --width 192 --height 108 -o "$OUT/vid/twist.png" >/dev/null 2>&1 \
    && "$ARLIGHT" render --demo twist --frames 30 --fps 120 --width 192 --height 108 -o "$OUT/vid/plate.avi" >/dev/null 2>&1 \
    && "$ARLIGHT" render "$OUT/vid/plate-only.json" --background "$OUT/vid/plate.avi" --video-quality 8 -o "$OUT/vid/comp.mp4" >"$OUT/vid/comp.txt" 2>/dev/null \
    && [ "$(cat "$OUT/vid/comp.txt")" = "$OUT/vid/comp.mp4" ] && grep -aq avc1 "$OUT/vid/comp.mp4" \
    && "$ARLIGHT" render "$OUT/vid/plate-only.json" --background "$OUT/vid/comp.mp4" -o "$OUT/vid/back.png" >/dev/null 2>&1 \
    && python3 "$FRAMES" order "$OUT/vid/back_%04d.png" "$OUT/vid/twist_%04d.png" 30 192 108 >/dev/null; then
    pass "video round trip (H.264): 30 frames in, 30 out, same size and order"; else fail "video round trip (H.264): 30 frames in, 30 out, same size and order"; fi
echo "not a video" >"$OUT/vid/junk.mp4"
# Damaged packets: FFmpeg stops there; the render used to end early with exit 0. Neither a video nor the
# frames of a sequence written before the damage are left.
# (MPEG-4 part 2: H.264's decoder conceals damaged packets instead, docs/limits.md.)
"$ARLIGHT" render "$OUT/vid/plate-only.json" --background "$OUT/vid/plate.avi" --video-codec mpeg4 -o "$OUT/vid/part2.mp4" >/dev/null 2>&1
python3 -c "import sys; b = bytearray(open(sys.argv[1], 'rb').read()); n = len(b) * 45 // 100; b[n:n + 2000] = b'\xab' * 2000; open(sys.argv[2], 'wb').write(b)" "$OUT/vid/part2.mp4" "$OUT/vid/damaged.mp4"
expect_error "render: a plate video with a corrupt packet" "$OUT/vid/o45.mp4" "damaged.mp4: frame 14 of 30 cannot be decoded (corrupt or truncated video)" -- "$ARLIGHT" render "$OUT/vid/plate-only.json" --background "$OUT/vid/damaged.mp4" -o "$OUT/vid/o45.mp4"
expect_error "render: frames from a plate video with a corrupt packet" "$OUT/vid/o46" "damaged.mp4: frame 14 of 30" -- "$ARLIGHT" render "$OUT/vid/plate-only.json" --background "$OUT/vid/damaged.mp4" -o "$OUT/vid/o46.png"
expect_error "render: a plate video that cannot be opened" "$OUT/vid/o40.mp4" "junk.mp4: " -- "$ARLIGHT" render "$OUT/vid/plate-only.json" --background "$OUT/vid/junk.mp4" -o "$OUT/vid/o40.mp4"
expect_error "render: a missing plate video" "$OUT/vid/o41.png" "gone.mp4: cannot open: no such file" -- "$ARLIGHT" render "$OUT/vid/plate-only.json" --background "$OUT/vid/gone.mp4" -o "$OUT/vid/o41.png"
expect_error "render: video to a missing folder" "" "cannot write: folder" -- "$ARLIGHT" render --demo twist --frames 2 -o "$OUT/vid/nowhere/x.mp4"
expect_error "render: bad --lights" "$OUT/badlights.png" "--lights" -- "$ARLIGHT" render --demo demo --lights many -o "$OUT/badlights.png"

# Outputs that would destroy an input, or that cannot be written, are refused before anything is rendered.
mkdir -p "$OUT/inout"
cp "$ASSETS/plates/table.png" "$OUT/inout/plate.png"
cp "$OUT/demo.exr" "$OUT/inout/frame.exr"
plate_sum=$(md5sum <"$OUT/inout/plate.png")
expect_error "render: the output is the plate" "" "plate.png: is also an input; write the result elsewhere" -- "$ARLIGHT" render --background "$OUT/inout/plate.png" -o "$OUT/inout/plate.png"
expect_error "render: the output is the plate by another name" "" "is also an input" -- "$ARLIGHT" render --background "$OUT/inout/plate.png" -o "$OUT/inout/../inout/./plate.png"
if [ "$(md5sum <"$OUT/inout/plate.png")" = "$plate_sum" ]; then pass "the plate is untouched"; else fail "the plate was changed"; fi
expect_error "tonemap: the output is the input" "" "frame.exr: is also an input" -- "$ARLIGHT" tonemap "$OUT/inout/frame.exr" -o "$OUT/inout/frame.exr"
touch "$OUT/inout/afile"
expect_error "render: --passes names a file" "$OUT/inout/main.png" "afile: cannot write the passes there: it is a file" -- "$ARLIGHT" render --demo ar --passes "$OUT/inout/afile" -o "$OUT/inout/main.png"
# A frame the GPU cannot hold (here: llvmpipe in 6 GB of address space) is named with what it asked for.
expect_error "render: a frame beyond the GPU's memory" "$OUT/inout/huge.png" "frame size 16384x16384 with 4 samples (about 19.3 GB of GPU memory)" -- bash -c "ulimit -v 6000000; exec \"\$0\" \"\$@\"" "$ARLIGHT" render --demo demo --width 16384 --height 16384 -o "$OUT/inout/huge.png"
# Ctrl-C (INT) and TERM while a video is written remove its hidden partial file.
for sig in INT TERM; do
    rm -rf "$OUT/sig" && mkdir -p "$OUT/sig"
    "$ARLIGHT" render --demo twist --frames 3000 --width 96 --height 64 -o "$OUT/sig/long.mp4" 2>/dev/null &
    pid=$!
    for _ in $(seq 1 300); do ls -A "$OUT/sig" | grep -q partial && break; sleep 0.1; done
    seen=$(ls -A "$OUT/sig")
    kill -"$sig" "$pid"
    wait "$pid"
    rc=$?
    if [ -n "$seen" ] && [ -z "$(ls -A "$OUT/sig")" ] && [ "$rc" -ge 128 ]; then
        pass "render: $sig leaves no partial video (exit $rc)"; else fail "render: $sig left '$(ls -A "$OUT/sig")' (saw '$seen', exit $rc)"; fi
done

# arlight diff: equal pictures, a threshold missed, and malformed input.
"$ARLIGHT" render --demo demo --width 64 --height 48 -o "$OUT/diff-a.png" >/dev/null 2>&1
"$ARLIGHT" render --demo demo --width 64 --height 48 --ao off -o "$OUT/diff-b.png" >/dev/null 2>&1
if "$ARLIGHT" diff "$OUT/diff-a.png" "$OUT/diff-a.png" --min-psnr 99 2>/dev/null | grep -q '"psnr_db": "inf"'; then pass "diff: equal pictures"; else fail "diff: equal pictures"; fi
expect_error "diff: below the threshold" "" "is below 99" -- "$ARLIGHT" diff "$OUT/diff-a.png" "$OUT/diff-b.png" --min-psnr 99 -o "$OUT/diff-ab.png"
if [ -s "$OUT/diff-ab.png" ]; then pass "diff: difference picture written"; else fail "diff: difference picture written"; fi
head -c 100 "$OUT/diff-a.png" >"$OUT/diff-cut.png"
expect_error "diff: a truncated PNG" "" "diff-cut.png" -- "$ARLIGHT" diff "$OUT/diff-a.png" "$OUT/diff-cut.png"
expect_error "diff: sizes differ" "" "differ in size" -- "$ARLIGHT" diff "$OUT/diff-a.png" "$OUT/demo.png"

# Hostile files (libs/io/tests/data): a glTF accessor count of 2^62 (it crashed), a Radiance run of 0 (it hung).
DATA="$(cd "$(dirname "$0")/../../../libs/io/tests/data" && pwd)"
# A model brought into the demo shows its own materials, as with a scene file that has no `material`
# (the demo's material was applied to every model: all came out white); --material overrides them.
sed -e '/"material"/d' -e "s|\.\./hdri/|$ASSETS/hdri/|" -e 's|"scale": 1.0}|"scale": 1.0, "fit": false}|' "$ASSETS/scenes/demo.json" >"$OUT/nomaterial.json"
"$ARLIGHT" render --demo demo --model "$DATA/triangle.gltf" --width 96 --height 54 -o "$OUT/own-demo.png" >/dev/null 2>&1
"$ARLIGHT" render "$OUT/nomaterial.json" --model "$DATA/triangle.gltf" --width 96 --height 54 -o "$OUT/own-scene.png" >/dev/null 2>&1
"$ARLIGHT" render --demo demo --model "$DATA/triangle.gltf" --material diffuse --width 96 --height 54 -o "$OUT/own-diffuse.png" >/dev/null 2>&1
if "$ARLIGHT" diff "$OUT/own-demo.png" "$OUT/own-scene.png" --min-psnr 99 >/dev/null 2>&1 \
    && ! "$ARLIGHT" diff "$OUT/own-demo.png" "$OUT/own-diffuse.png" --min-psnr 40 >/dev/null 2>&1; then
    pass "render --model: the file's materials, --material overrides"; else fail "render --model: the file's materials, --material overrides"; fi
# Placement flags for the common jobs without a scene file: the same picture as the scene keys they set.
sed -e "s|\.\./|$ASSETS/|g" -e 's|"camera": {[^}]*}|"camera": {"fov": 30, "yaw": 60, "pitch": 15, "distance": 0}|' \
    -e 's|"rotation": 0, "scale": 1.0}|"rotation": 45, "scale": 0.5, "position": [0, 0.1, 0]}|' \
    -e 's|park.exr", "rotation": 0|park.exr", "rotation": 90|' "$ASSETS/scenes/demo.json" >"$OUT/placed.json"
"$ARLIGHT" render "$OUT/placed.json" --width 96 --height 54 -o "$OUT/placed-scene.png" >/dev/null 2>&1
"$ARLIGHT" render --demo demo --width 96 --height 54 -o "$OUT/placed-default.png" >/dev/null 2>&1
"$ARLIGHT" render --demo demo --scale 0.5 --rotation 45 --position 0,0.1,0 --env-rotation 90 --fov 30 --orbit 60,15,0 --width 96 --height 54 -o "$OUT/placed-flags.png" >/dev/null 2>&1
if "$ARLIGHT" diff "$OUT/placed-scene.png" "$OUT/placed-flags.png" --min-psnr 99 >/dev/null 2>&1 \
    && ! "$ARLIGHT" diff "$OUT/placed-scene.png" "$OUT/placed-default.png" --min-psnr 40 >/dev/null 2>&1; then
    pass "render: --scale --rotation --position --env-rotation --fov --orbit set their scene keys"; else fail "render: placement flags"; fi
expect_error "render: a malformed --orbit" "$OUT/orbit.png" "--orbit: expected YAW,PITCH,DIST, got '10,20'" -- "$ARLIGHT" render --demo demo --orbit 10,20 -o "$OUT/orbit.png"
expect_error "ao: a glTF accessor count that wraps" "$OUT/wrap.ply" "reads past the end of its buffer" -- timeout 60 "$ARLIGHT" ao "$DATA/huge-count.gltf" -o "$OUT/wrap.ply"
expect_error "render: a glTF accessor offset that wraps" "$OUT/wrap.png" "reads past the end of its buffer" -- timeout 60 "$ARLIGHT" render --demo demo --model "$DATA/huge-offset.gltf" -o "$OUT/wrap.png"
expect_error "ao: a glTF buffer outside the model's folder" "$OUT/escape.ply" "outside the model's folder" -- "$ARLIGHT" ao "$DATA/outside/escape.gltf" -o "$OUT/escape.ply"
expect_error "render: an MTL texture outside the model's folder" "$OUT/escape.png" "outside the model's folder" -- "$ARLIGHT" render --demo demo --model "$DATA/outside/texture.obj" -o "$OUT/escape.png"
echo '[[0, 1e999, 0]]' >"$OUT/huge-number.json"
expect_error "probe irradiance: a number that does not fit" "" "huge-number.json: not valid JSON" -- "$ARLIGHT" probe irradiance "$ASSETS/hdri/studio.exr" --normals "$OUT/huge-number.json"
echo '{"camera": {"fov": 1e999}}' >"$OUT/huge-number-scene.json"
expect_error "render: a scene number that does not fit" "$OUT/hn.png" "huge-number-scene.json: not valid JSON" -- "$ARLIGHT" render "$OUT/huge-number-scene.json" -o "$OUT/hn.png"
expect_error "render: a sequence field a billion digits wide" "$OUT/wide.png" "wider than 12 digits" -- timeout 60 "$ARLIGHT" render --demo demo --env-sequence "$OUT/p_%0999999999d.exr" -o "$OUT/wide.png"
echo '{"environment": {"file": "'"$ASSETS"'/hdri/studio.exr"}, "camera": {"position": [0, 1, 0], "target": [0, 1, 0]}}' >"$OUT/cam-same.json"
expect_error "render: a camera at its target" "$OUT/cam.png" "looks nowhere" -- "$ARLIGHT" render "$OUT/cam-same.json" -o "$OUT/cam.png"
echo '{"environment": {"file": "'"$ASSETS"'/hdri/studio.exr"}, "camera": {"position": [0, 2, 0], "target": [0, 0, 0]}}' >"$OUT/cam-up.json"
expect_error "render: a camera looking along its up" "$OUT/cam2.png" "parallel to the view" -- "$ARLIGHT" render "$OUT/cam-up.json" -o "$OUT/cam2.png"
expect_error "render: a Radiance run of 0" "$OUT/rle0.png" "bad run-length data" -- timeout 60 "$ARLIGHT" render --demo demo --env "$DATA/rle-zero-run.hdr" -o "$OUT/rle0.png"
expect_error "tonemap: a header-only Radiance file" "$OUT/hdronly.png" "no pixel data" -- timeout 60 "$ARLIGHT" tonemap "$DATA/header-only.hdr" -o "$OUT/hdronly.png"

if [ $failures -ne 0 ]; then echo "$failures CLI test(s) failed"; exit 1; fi
echo "all CLI tests passed"
