"""PNG reading and writing for the bench scripts (compare_llvmpipe.py,
compare_threejs.py), in Python's standard library: 8-bit RGB and RGBA,
non-interlaced, as Tessera, the OpenGL reference and Chromium write them.
Rows are unfiltered on whole-row integers where the filter allows it."""

import re
import struct
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class Image:
    def __init__(self, width, height, channels, pixels):
        self.width, self.height, self.channels, self.pixels = width, height, channels, pixels

    def rgb_planes(self):
        """The R, G and B bytes of every pixel, one bytes object per channel."""
        n = self.channels
        return [self.pixels[c::n] for c in range(3)]

    def rgb(self):
        """The pixels as packed RGB bytes."""
        if self.channels == 3:
            return bytes(self.pixels)
        out = bytearray(self.width * self.height * 3)
        for c in range(3):
            out[c::3] = self.pixels[c::self.channels]
        return bytes(out)


def _masks(length):
    low = int.from_bytes(b"\x7f" * length, "little")
    return low, low ^ int.from_bytes(b"\xff" * length, "little")


def _add_bytes(a, b, low, high):
    # Byte-wise a + b mod 256 on whole rows held as integers: add the low 7
    # bits of each byte (no carry crosses a byte), then xor in the top bits.
    return ((a & low) + (b & low)) ^ ((a ^ b) & high)


# Runs of bytes where Paeth's prediction is the left byte and the filtered
# byte is 0 (see _paeth_row): long enough to be worth a slice copy.
_COPY_RUN = re.compile(rb"\x00{24,}")


def _paeth_row(row, prior, bpp, full):
    """Undoes Paeth on one row. Where the row above is flat (up == up-left)
    the prediction is the left byte, so where the filtered bytes are also 0
    the row repeats its last pixel: such runs, the background's, are copied
    as slices and only the rest goes byte by byte."""
    stride = len(row)
    r = bytearray(row)
    for i in range(bpp):
        r[i] = (r[i] + prior[i]) & 0xFF
    p = int.from_bytes(prior, "little")
    flat = ((p ^ (p << (8 * bpp))) & full) | int.from_bytes(row, "little")
    flat = flat.to_bytes(stride, "little")
    i = bpp
    for m in _COPY_RUN.finditer(flat, bpp):
        start, end = m.span()
        for j in range(i, start):
            a = r[j - bpp]
            b = prior[j]
            c = prior[j - bpp]
            pa = b - c if b > c else c - b
            pb = a - c if a > c else c - a
            pc = a + b - c - c
            if pc < 0:
                pc = -pc
            if pa <= pb and pa <= pc:
                pred = a
            elif pb <= pc:
                pred = b
            else:
                pred = c
            r[j] = (r[j] + pred) & 0xFF
        n = end - start
        r[start:end] = (r[start - bpp:start] * (n // bpp + 1))[:n]
        i = end
    for j in range(i, stride):
        a = r[j - bpp]
        b = prior[j]
        c = prior[j - bpp]
        pa = b - c if b > c else c - b
        pb = a - c if a > c else c - a
        pc = a + b - c - c
        if pc < 0:
            pc = -pc
        if pa <= pb and pa <= pc:
            pred = a
        elif pb <= pc:
            pred = b
        else:
            pred = c
        r[j] = (r[j] + pred) & 0xFF
    return bytes(r)


def _unfilter(filtered, width, height, bpp):
    stride = width * bpp
    if len(filtered) < (stride + 1) * height:
        raise ValueError("image data is shorter than its size says")
    low, high = _masks(stride)
    full = low | high
    out = bytearray(stride * height)
    prior = bytes(stride)
    pos = 0
    for y in range(height):
        ftype = filtered[pos]
        row = filtered[pos + 1:pos + 1 + stride]
        pos += stride + 1
        if ftype == 0:
            cur = row
        elif ftype == 1:  # Sub: a running sum per channel, as a log-step scan
            x = int.from_bytes(row, "little")
            shift = bpp
            while shift < stride:
                x = _add_bytes(x, (x << (8 * shift)) & full, low, high)
                shift *= 2
            cur = x.to_bytes(stride, "little")
        elif ftype == 2:  # Up
            cur = _add_bytes(int.from_bytes(row, "little"), int.from_bytes(prior, "little"),
                             low, high).to_bytes(stride, "little")
        elif ftype == 3:  # Average of left and up; sequential
            r = bytearray(row)
            for i in range(bpp):
                r[i] = (r[i] + (prior[i] >> 1)) & 0xFF
            for i in range(bpp, stride):
                r[i] = (r[i] + ((r[i - bpp] + prior[i]) >> 1)) & 0xFF
            cur = bytes(r)
        elif ftype == 4:
            cur = _paeth_row(row, prior, bpp, full)
        else:
            raise ValueError("unknown PNG filter type %d in row %d" % (ftype, y))
        out[y * stride:(y + 1) * stride] = cur
        prior = cur
    return bytes(out)


def decode_png(data):
    """8-bit RGB or RGBA, not interlaced (what both renderers write)."""
    if data[:8] != PNG_SIGNATURE:
        raise ValueError("not a PNG file")
    pos, header, idat = 8, None, []
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length:
            raise ValueError("truncated %s chunk" % kind.decode("latin-1"))
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError("no IHDR chunk")
    width, height, depth, color_type, _, _, interlace = header
    if depth != 8 or color_type not in (2, 6) or interlace != 0:
        raise ValueError("only 8-bit RGB or RGBA non-interlaced PNGs are read (this one: depth %d, colour type %d,"
                         " interlace %d)" % (depth, color_type, interlace))
    channels = 4 if color_type == 6 else 3
    return Image(width, height, channels, _unfilter(zlib.decompress(b"".join(idat)), width, height, channels))


def _chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)


def write_png_rgb(path, width, height, rgb):
    stride = width * 3
    raw = b"".join(b"\x00" + rgb[y * stride:(y + 1) * stride] for y in range(height))
    with open(path, "wb") as f:
        f.write(PNG_SIGNATURE + _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
                + _chunk(b"IDAT", zlib.compress(raw, 6)) + _chunk(b"IEND", b""))
