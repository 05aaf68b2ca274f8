#!/usr/bin/python3
"""Writes the PLY and .serialized seed corpora of the mesh fuzz targets (fuzz/corpus/ply,
fuzz/corpus/serialized): tiny files covering each format's variants. Run from the repository
root: /usr/bin/python3 tools/make_mesh_fuzz_seeds.py"""

import os
import struct
import zlib

PYRAMID = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 0.5, 1)]
FACES = [(0, 3, 2, 1), (0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]


def header(fmt, elements):
    return ("ply\nformat %s 1.0\n%send_header\n" % (fmt, elements)).encode()


def ply_seeds():
    xyz = "property float x\nproperty float y\nproperty float z\n"
    faces = "element face 5\nproperty list uchar int vertex_indices\n"
    seeds = {}
    text = "".join("%g %g %g\n" % p for p in PYRAMID)
    text += "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in FACES)
    seeds["pyramid_ascii.ply"] = header("ascii", "element vertex 5\n" + xyz + faces) + text.encode()
    # Little endian with normals and uvs, double coordinates.
    body = b""
    for i, p in enumerate(PYRAMID):
        body += struct.pack("<3d3f2f", *p, 0, 0, 1, i * 0.25, 1 - i * 0.25)
    for f in FACES:
        body += struct.pack("<B%di" % len(f), len(f), *f)
    seeds["pyramid_le_normals_uv.ply"] = header(
        "binary_little_endian",
        "element vertex 5\nproperty double x\nproperty double y\nproperty double z\n"
        "property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\n" + faces) + body
    # Big endian triangle strips with a restart.
    grid = [(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0), (1, 1, 0), (2, 1, 0)]
    strip = [0, 3, 1, 4, 2, 5, -1, 0, 3, 4]
    body = b"".join(struct.pack(">3f", *p) for p in grid) + struct.pack(">i%di" % len(strip), len(strip), *strip)
    seeds["strips_be.ply"] = header(
        "binary_big_endian", "element vertex 6\n" + xyz + "element tristrips 1\nproperty list int int vertex_indices\n") + body
    # Unknown elements and properties, lists among them, to be skipped.
    body = struct.pack("<BIhh", 1, 2, 7, 8)
    for p in PYRAMID:
        body += struct.pack("<fBfff", p[0], 1, 9.0, p[1], p[2])
    for f in FACES:
        body += struct.pack("<B%dIB" % len(f), len(f), *f, 200)
    seeds["skipped_le.ply"] = header(
        "binary_little_endian",
        "element material 1\nproperty uchar red\nproperty list uint short names\n"
        "element vertex 5\nproperty float x\nproperty list uchar float extra\nproperty float y\nproperty float z\n"
        "element face 5\nproperty list uchar uint vertex_index\nproperty uchar grey\n") + body
    # Mesh attributes as Mitsuba names them: a colour, a 1-channel run, a 2-channel one (not an
    # attribute), face values on a zero-area triangle, a polygon and a triangle.
    seeds["attributes_ascii.ply"] = header(
        "ascii",
        "element vertex 4\n" + xyz + "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property float temp_x\nproperty float pair_1\nproperty float pair_2\nelement face 3\n"
        "property list uchar int vertex_indices\nproperty float tint_r\nproperty float tint_g\n"
        "property float tint_b\nproperty short id_0\n") + (
        "-1 -1 0 255 0 0 0.5 1 2\n1 -1 0 0 255 0 1.5 1 2\n1 1 0 0 0 255 2.5 1 2\n-1 1 0 255 255 255 3.5 1 2\n"
        "3 0 1 1 9 9 9 1\n4 0 1 2 3 0.1 0.2 0.3 -7\n3 0 2 3 0.4 0.5 0.6 300\n").encode()
    return seeds


def shape(version, doubles, normals=False, uvs=False, colors=False, dz=0.0):
    positions = [0, 0, dz, 1, 0, dz, 1, 1, dz, 0, 1, dz]
    flags = (0x2000 if doubles else 0x1000) | (1 if normals else 0) | (2 if uvs else 0) | (8 if colors else 0)
    real = "d" if doubles else "f"
    data = struct.pack("<I", flags)
    if version == 4:
        data += b"quad\0"
    data += struct.pack("<QQ", 4, 2)
    data += struct.pack("<12" + real, *positions)
    if normals:
        data += struct.pack("<12" + real, *([0, 0, 1] * 4))
    if uvs:
        data += struct.pack("<8" + real, 0, 0, 1, 0, 1, 1, 0, 1)
    if colors:
        data += struct.pack("<12" + real, *([0.5] * 12))
    data += struct.pack("<6I", 0, 1, 2, 0, 2, 3)
    return struct.pack("<HH", 0x041C, version) + zlib.compress(data)


def serialized_file(version, shapes):
    out, offsets = b"", []
    for s in shapes:
        offsets.append(len(out))
        out += s
    out += b"".join(struct.pack("<Q" if version == 4 else "<I", o) for o in offsets)
    return out + struct.pack("<I", len(shapes))


def serialized_seeds():
    return {
        "quad_v4_single.serialized": serialized_file(4, [shape(4, False)]),
        "quad_v3_double_normals.serialized": serialized_file(3, [shape(3, True, normals=True)]),
        "quad_v4_uv_colors.serialized": serialized_file(4, [shape(4, False, uvs=True, colors=True)]),
        "two_shapes_v4.serialized": serialized_file(4, [shape(4, False), shape(4, True, normals=True, dz=1)]),
    }


def main():
    for target, seeds in (("ply", ply_seeds()), ("serialized", serialized_seeds())):
        folder = os.path.join("fuzz", "corpus", target)
        os.makedirs(folder, exist_ok=True)
        for name, data in seeds.items():
            with open(os.path.join(folder, name), "wb") as f:
                f.write(data)


if __name__ == "__main__":
    main()
