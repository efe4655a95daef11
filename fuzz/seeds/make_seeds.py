#!/usr/bin/env python3
"""Writes the hand-made fuzz seeds beside this script (gltf/, obj/): small
valid files that reach the parts of the loaders the test assets' models do
not (skins, morph targets, a sparse accessor, every animation path and
interpolation, cameras, KHR_lights_punctual, KHR_texture_transform, PNG and
JPEG images, LINE_LOOP; OBJ with MTL texture options), so that libFuzzer
starts deep. Rerun after changing it and commit its output; scripts/fuzz.sh
copies the seeds next to the ones it takes from tests/assets."""
import base64
import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))

# An 8 x 8 baseline JPEG (libjpeg-turbo, quality 50, optimized Huffman tables).
JPEG = bytes.fromhex("ffd8ffe000104a46494600010100000100010000ffdb004300100b0c0e0c0a100e0d0e1211101318281a181616183123251d283a333d3c3933383740485c4e404457453738506d51575f626768673e4d71797064785c656763ffdb0043011112121815182f1a1a2f634238426363636363636363636363636363636363636363636363636363636363636363636363636363636363636363636363636363ffc00011080008000803012200021101031101ffc4001500010100000000000000000000000000000003ffc40017100101010100000000000000000000000000052231ffc4001501010100000000000000000000000000000204ffc4001b11000201050000000000000000000000000304000112132131ffda000c03010002110311003f0084f85cc009cac92eec68365c34dcffd9")


def png_rgba(width, height, pixels):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    rows = b"".join(b"\0" + pixels[y * width * 4:(y + 1) * width * 4] for y in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


PNG = png_rgba(2, 2, bytes([255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 128, 255, 255, 255, 0]))


class Buffer:
    def __init__(self):
        self.data = bytearray()
        self.views = []

    def view(self, payload, target=None, stride=None):
        while len(self.data) % 4:
            self.data.append(0)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(payload)}
        if target:
            view["target"] = target
        if stride:
            view["byteStride"] = stride
        self.data += payload
        self.views.append(view)
        return len(self.views) - 1


def floats(values):
    return struct.pack("<%df" % len(values), *values)


def features(binary):
    buf = Buffer()
    accessors = []

    def accessor(view, component, count, kind, **extra):
        accessors.append(dict(bufferView=view, componentType=component, count=count, type=kind, **extra))
        return len(accessors) - 1

    positions = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]
    pos = accessor(buf.view(floats(positions), 34962, 12), 5126, 4, "VEC3", min=[0, 0, 0], max=[1, 1, 0])
    nrm = accessor(buf.view(floats([0, 0, 1] * 4), 34962), 5126, 4, "VEC3")
    uv = accessor(buf.view(floats([0, 1, 1, 1, 1, 0, 0, 0]), 34962), 5126, 4, "VEC2")
    col = accessor(buf.view(bytes([255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128]), 34962),
                   5121, 4, "VEC4", normalized=True)
    jnt = accessor(buf.view(bytes([0, 1, 0, 0] * 4), 34962), 5121, 4, "VEC4")
    wgt = accessor(buf.view(floats([0.75, 0.25, 0, 0] * 4), 34962), 5126, 4, "VEC4")
    idx = accessor(buf.view(struct.pack("<6H", 0, 1, 2, 0, 2, 3), 34963), 5123, 6, "SCALAR")
    # The morph target: zeros with one displaced vertex, as a sparse accessor.
    target = len(accessors)
    accessors.append({"componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0.5],
                      "sparse": {"count": 1,
                                 "indices": {"bufferView": buf.view(bytes([2])), "componentType": 5121},
                                 "values": {"bufferView": buf.view(floats([0, 0, 0.5]))}}})
    ibm = accessor(buf.view(floats([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] +
                                   [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1])), 5126, 2, "MAT4")
    times = accessor(buf.view(floats([0, 0.5, 1])), 5126, 3, "SCALAR", min=[0], max=[1])
    trans = accessor(buf.view(floats([0, 0, 0, 0, 1, 0, 0, 0, 0])), 5126, 3, "VEC3")
    rot_keys = []
    for value in ([0, 0, 0, 1], [0, 0, 0.7071068, 0.7071068], [0, 0, 1, 0]):
        rot_keys += [0, 0, 0, 0] + value + [0, 0, 0, 0]  # in-tangent, value, out-tangent
    rot = accessor(buf.view(floats(rot_keys)), 5126, 9, "VEC4")
    morph = accessor(buf.view(floats([0, 1, 0])), 5126, 3, "SCALAR")

    images = []
    for mime, data in (("image/png", PNG), ("image/jpeg", JPEG)):
        if binary:
            images.append({"bufferView": buf.view(data), "mimeType": mime})
        else:
            images.append({"uri": "data:%s;base64,%s" % (mime, base64.b64encode(data).decode())})

    transform = {"KHR_texture_transform": {"offset": [0.5, 0], "rotation": 0.3, "scale": [2, 2], "texCoord": 0}}
    gltf = {
        "asset": {"version": "2.0", "generator": "tessera fuzz/seeds/make_seeds.py"},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_emissive_strength",
                           "KHR_materials_unlit"],
        "scene": 0,
        "scenes": [{"name": "seed", "nodes": [0]}],
        "nodes": [
            {"name": "root", "children": [1, 2, 3, 4, 6], "scale": [2, 2, 2]},
            {"name": "skinned", "mesh": 0, "skin": 0, "weights": [0.5]},
            {"name": "joint0", "children": [5], "translation": [0, 0.5, 0]},
            {"name": "camera", "camera": 0,
             "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1]},
            {"name": "spot", "rotation": [-0.3826834, 0, 0, 0.9238795], "translation": [0, 3, 3],
             "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "joint1", "translation": [0, 0.5, 0], "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"name": "ortho", "camera": 1, "extensions": {"KHR_lights_punctual": {"light": 2}}},
        ],
        "meshes": [{"name": "quad", "weights": [0.25], "primitives": [
            {"attributes": {"POSITION": pos, "NORMAL": nrm, "TEXCOORD_0": uv, "TEXCOORD_1": uv, "COLOR_0": col,
                            "JOINTS_0": jnt, "WEIGHTS_0": wgt},
             "indices": idx, "material": 0, "mode": 4, "targets": [{"POSITION": target}]},
            {"attributes": {"POSITION": pos}, "material": 1, "mode": 2, "targets": [{"POSITION": target}]},
        ]}],
        "skins": [{"name": "skin", "joints": [2, 5], "inverseBindMatrices": ibm, "skeleton": 2}],
        "animations": [{"name": "all paths", "channels": [
            {"sampler": 0, "target": {"node": 2, "path": "translation"}},
            {"sampler": 1, "target": {"node": 5, "path": "rotation"}},
            {"sampler": 2, "target": {"node": 1, "path": "weights"}},
            {"sampler": 3, "target": {"node": 0, "path": "scale"}},
        ], "samplers": [
            {"input": times, "output": trans, "interpolation": "LINEAR"},
            {"input": times, "output": rot, "interpolation": "CUBICSPLINE"},
            {"input": times, "output": morph, "interpolation": "STEP"},
            {"input": times, "output": trans},
        ]}],
        "materials": [
            {"name": "masked", "pbrMetallicRoughness": {
                "baseColorFactor": [1, 0.5, 0.5, 1], "baseColorTexture": {"index": 0, "extensions": transform},
                "metallicFactor": 0.1, "roughnessFactor": 0.8, "metallicRoughnessTexture": {"index": 1}},
             "normalTexture": {"index": 0, "scale": 0.5, "texCoord": 1},
             "occlusionTexture": {"index": 1, "strength": 0.7},
             "emissiveTexture": {"index": 1}, "emissiveFactor": [1, 1, 0],
             "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 3}},
             "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": True},
            {"name": "unlit", "alphaMode": "BLEND", "extensions": {"KHR_materials_unlit": {}}},
        ],
        "textures": [{"sampler": 0, "source": 0}, {"source": 1}],
        "samplers": [{"magFilter": 9728, "minFilter": 9987, "wrapS": 33648, "wrapT": 33071}],
        "images": images,
        "cameras": [
            {"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1, "zfar": 100, "aspectRatio": 1.5}},
            {"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 2, "znear": 0.1, "zfar": 10}},
        ],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "spot", "color": [1, 0.9, 0.8], "intensity": 50, "range": 20,
             "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
            {"type": "point", "intensity": 10},
            {"type": "directional", "name": "sun"},
        ]}},
        "accessors": accessors,
        "bufferViews": buf.views,
    }
    data = bytes(buf.data)
    if not binary:
        gltf["buffers"] = [{"byteLength": len(data),
                            "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}]
        return json.dumps(gltf, separators=(",", ":")).encode()
    gltf["buffers"] = [{"byteLength": len(data)}]
    text = json.dumps(gltf, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    data += b"\0" * (-len(data) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(data), b"BIN\0") + data
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


OBJ = b"""# obj_fuzz seed: groups, objects, negative and partial indices, a quad,
# a polygon, lines, points, smoothing groups and materials from fuzz.mtl,
# their maps all obj_fuzz's fuzz.png.
mtllib fuzz.mtl
o seed
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0 1 0 0
v 0.5 1.5 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
g front
usemtl textured
s 1
f 1/1/1 2/2/1 3/3/1 4/4/1
g back
usemtl plain
s off
f -1//-1 -3//-1 -2//-1
f 1 2 5 4 3
l 1 2 3
p 5
g
f 1/1 2/2 3/3
#tessera-fuzz-mtl
newmtl textured
Ka 0.1 0.1 0.1
Kd 0.8 0.7 0.6
Ks 0.5 0.5 0.5
Ke 0 0 0.2
Ns 96
Ni 1.5
d 0.9
illum 2
map_Kd -s 2 2 1 -o 0.5 0 0 -clamp on fuzz.png
map_Ks fuzz.png
map_d fuzz.png
map_Bump -bm 0.5 fuzz.png
norm fuzz.png
newmtl plain
Kd 0.2 0.2 0.9
Tr 0.25
Pr 0.4
Pm 1
"""


def main():
    for target in ("gltf", "obj"):
        os.makedirs(os.path.join(HERE, target), exist_ok=True)
    outputs = {
        "gltf/minimal.gltf": b'{"asset":{"version":"2.0"}}',
        "gltf/features.gltf": features(binary=False),
        "gltf/features.glb": features(binary=True),
        "obj/features.obj": OBJ,
    }
    for name, data in outputs.items():
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
