#!/usr/bin/env python3
"""Checks numbered PNG frames against reference frames, for the CLI tests (no numpy or PIL needed).

    frames.py order GOT_PATTERN WANT_PATTERN COUNT WIDTH HEIGHT
    frames.py pixeldiff A.png B.png X Y
    frames.py meandiff A.png B.png
    frames.py compare A.png B.png
    frames.py stats A.png

GOT_PATTERN and WANT_PATTERN are printf patterns with one %d field (frame_%04d.png). Passes when both
sequences have COUNT frames of WIDTH x HEIGHT, and every frame k of GOT is closer (mean absolute
difference of its 8-bit RGB) to frame k of WANT than to any other: the same frames in the same order.
pixeldiff prints the largest 8-bit channel difference of two same-size PNGs at pixel (X, Y); meandiff
their mean absolute difference over every channel; compare the fractions of pixels where A is brighter
than B, and darker, by more than 2 codes (sum of RGB); stats the mean and the standard deviation.
"""
import struct
import sys
import zlib


def read_png(path):
    """8-bit RGB or RGBA, non-interlaced PNG -> (width, height, RGB bytes)."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", data[16:29])
    if depth != 8 or ctype not in (2, 6) or interlace:
        raise SystemExit(f"{path}: only 8-bit RGB/RGBA non-interlaced PNGs are read here")
    idat, i = b"", 8
    while i < len(data):
        n, kind = struct.unpack(">I4s", data[i:i + 8])
        if kind == b"IDAT":
            idat += data[i + 8:i + 8 + n]
        i += 12 + n
    bpp = 3 if ctype == 2 else 4
    stride = width * bpp
    raw = zlib.decompress(idat)
    prev = bytearray(stride)
    rgb = bytearray()
    for y in range(height):
        start = y * (stride + 1)
        kind, row = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for x in range(stride):
            a = row[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if kind == 1:
                row[x] = (row[x] + a) & 255
            elif kind == 2:
                row[x] = (row[x] + b) & 255
            elif kind == 3:
                row[x] = (row[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                row[x] = (row[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(width):
            rgb += row[x * bpp:x * bpp + 3]
        prev = row
    return width, height, bytes(rgb)


def difference(a, b):
    return sum(abs(x - y) for x, y in zip(a, b)) / len(a)


def order(got_pattern, want_pattern, count, width, height):
    got, want = [], []
    for pattern, frames in ((got_pattern, got), (want_pattern, want)):
        for k in range(count):
            w, h, rgb = read_png(pattern % k)
            if (w, h) != (width, height):
                raise SystemExit(f"{pattern % k}: {w}x{h}, expected {width}x{height}")
            frames.append(rgb[::7])  # every 7th byte: enough to tell frames apart, quick in pure Python
        try:
            open(pattern % count, "rb")
            raise SystemExit(f"{pattern % count}: more than {count} frames")
        except FileNotFoundError:
            pass
    for k, g in enumerate(got):
        d = [difference(g, w) for w in want]
        best = min(range(count), key=lambda j: d[j])
        if best != k:
            raise SystemExit(f"frame {k} looks like reference frame {best} ({d[best]:.2f} against {d[k]:.2f})")
    print(f"{count} frames of {width}x{height} in order")


def pixeldiff(a_path, b_path, x, y):
    wa, ha, a = read_png(a_path)
    wb, hb, b = read_png(b_path)
    if (wa, ha) != (wb, hb):
        raise SystemExit(f"{a_path} is {wa}x{ha} but {b_path} is {wb}x{hb}")
    i = 3 * (y * wa + x)
    print(max(abs(a[i + c] - b[i + c]) for c in range(3)))


def same_size(a_path, b_path):
    wa, ha, a = read_png(a_path)
    wb, hb, b = read_png(b_path)
    if (wa, ha) != (wb, hb):
        raise SystemExit(f"{a_path} is {wa}x{ha} but {b_path} is {wb}x{hb}")
    return a, b


def compare(a_path, b_path):
    a, b = same_size(a_path, b_path)
    brighter = darker = 0
    for i in range(0, len(a), 3):
        d = (a[i] + a[i + 1] + a[i + 2]) - (b[i] + b[i + 1] + b[i + 2])
        brighter += d > 2
        darker += d < -2
    n = len(a) // 3
    print(f"{brighter / n:.5f} {darker / n:.5f}")


def stats(path):
    _, _, a = read_png(path)
    mean = sum(a) / len(a)
    print(f"{mean:.3f} {(sum((x - mean) ** 2 for x in a) / len(a)) ** 0.5:.3f}")


if __name__ == "__main__":
    if len(sys.argv) == 7 and sys.argv[1] == "order":
        order(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6]))
    elif len(sys.argv) == 4 and sys.argv[1] == "meandiff":
        a, b = same_size(sys.argv[2], sys.argv[3])
        print(f"{difference(a, b):.4f}")
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        compare(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 3 and sys.argv[1] == "stats":
        stats(sys.argv[2])
    elif len(sys.argv) == 6 and sys.argv[1] == "pixeldiff":
        pixeldiff(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]))
    else:
        raise SystemExit(__doc__)
