#!/usr/bin/env python3
"""check_png.py FILE MIN_WIDTH MIN_HEIGHT: exit 0 if FILE is a valid PNG of at
least that size that is not blank. Decodes it with zlib (no imaging library):
CRC of every chunk, IHDR, IDAT inflated and unfiltered (PNG filter types 0-4),
then counts distinct colours and the share of non-background pixels."""
import struct
import sys
import zlib

path, min_w, min_h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
data = open(path, "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG signature"
pos, idat, ihdr = 8, b"", None
while pos < len(data):
    length, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + length]
    crc = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
    assert zlib.crc32(kind + body) & 0xFFFFFFFF == crc, f"bad CRC in {kind}"
    if kind == b"IHDR":
        ihdr = struct.unpack(">IIBBBBB", body)
    elif kind == b"IDAT":
        idat += body
    pos += 12 + length
    if kind == b"IEND":
        break
w, h, depth, ctype, _, _, interlace = ihdr
assert depth == 8 and ctype in (2, 6) and interlace == 0, f"unexpected PNG format {ihdr}"
bpp = 3 if ctype == 2 else 4
raw = zlib.decompress(idat)
stride = w * bpp
rows, prev, i = [], bytearray(stride), 0
for _ in range(h):
    f, line = raw[i], bytearray(raw[i + 1:i + 1 + stride])
    i += 1 + stride
    for x in range(stride):
        a = line[x - bpp] if x >= bpp else 0
        b = prev[x]
        c = prev[x - bpp] if x >= bpp else 0
        if f == 1:
            line[x] = (line[x] + a) & 255
        elif f == 2:
            line[x] = (line[x] + b) & 255
        elif f == 3:
            line[x] = (line[x] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    rows.append(bytes(line))
    prev = line
pixels = [r[x:x + 3] for r in rows[::4] for x in range(0, stride, 4 * bpp)]
background = max(set(pixels), key=pixels.count)
ink = sum(p != background for p in pixels) / len(pixels)
colours = len(set(pixels))
print(f"# {path}: {w}x{h}, {colours} colours in a 1/16 sample, {100 * ink:.1f} % not background")
sys.exit(0 if w >= min_w and h >= min_h and colours >= 8 and 0.02 <= ink <= 0.9 else 1)
