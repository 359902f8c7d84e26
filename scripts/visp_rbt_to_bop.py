#!/usr/bin/env python3
"""Converts ViSP's render-based-tracker sequence (lagadic/visp-images, folder rbt/) to a BOP dataset.

The sequence: 99 real 640x480 RGB-D frames of a desk with a cube and a dragon (and other objects),
a hand-held camera, an AprilTag board on the desk. The repository gives the object poses in the
first frame (rbt/sequence/init/<object>.json, camera-from-object, metres) and the board's pose in
every frame (rbt/sequence/apriltag_data.json "grid": camera-from-board, metres). The objects do not
move on the desk, so the ground truth of frame t is

    cam_from_obj(t) = cam_from_board(t) * inverse(cam_from_board(0)) * cam_from_obj(0)

and is as accurate as the board's pose (about 1-2 cm at the objects, see docs/real_data.md).

Output (BOP layout, docs/episode_format.md):

    OUT/camera.json                        fx, fy, cx, cy, width, height, depth_scale
    OUT/models/obj_000001.ply (cube), obj_000002.ply (dragon), models_info.json   millimetres
    OUT/test/000001/scene_camera.json      cam_K, depth_scale (1: depth PNG values are mm)
    OUT/test/000001/scene_gt.json          both objects in every image, cam_R_m2c, cam_t_m2c (mm)
    OUT/test/000001/rgb/NNNNNN.png         copied
    OUT/test/000001/depth/NNNNNN.png       16-bit, millimetres (from depth_image_NNNN.npz)

Nothing else: `rrbench track --bench OUT/test ...` derives episodes, visibility and masks.
The images are GPL-2.0 (visp-images): keep the output out of any repository you publish.

Usage:
    git clone https://github.com/lagadic/visp-images
    python3 scripts/visp_rbt_to_bop.py --visp-images visp-images --out data/visp_rbt

Only the Python standard library is used (the .npz depth files are read with zipfile).
"""

import argparse
import array
import json
import math
import os
import shutil
import struct
import sys
import tempfile
import zipfile
import zlib

OBJECTS = [("cube", 1), ("dragon", 2)]


def fail(path, field, expected):
    """One line naming file, field and expectation, exit code 2 (rrbench's convention)."""
    sys.stderr.write("%s: %s: expected %s\n" % (path, field, expected))
    sys.exit(2)


def read_json(path):
    try:
        with open(path) as stream:
            return json.load(stream)
    except (OSError, ValueError) as error:
        fail(path, "", "a readable JSON file (%s)" % error)


def matrix4(value, path, field):
    if not (isinstance(value, list) and len(value) == 4 and all(isinstance(r, list) and len(r) == 4 for r in value)):
        fail(path, field, "a 4x4 matrix")
    return [[float(x) for x in row] for row in value]


def multiply(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def inverse_rigid(m):
    r = [[m[j][i] for j in range(3)] for i in range(3)]  # transpose
    t = [-sum(r[i][k] * m[k][3] for k in range(3)) for i in range(3)]
    return [r[0] + [t[0]], r[1] + [t[1]], r[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]]


def orthonormalised(m):
    """The rotation part re-orthonormalised (Gram-Schmidt on the rows); the files keep ~1e-16."""
    rows = [m[i][:3] for i in range(3)]
    x = rows[0]
    n = math.sqrt(sum(v * v for v in x))
    x = [v / n for v in x]
    y = rows[1]
    d = sum(a * b for a, b in zip(x, y))
    y = [b - d * a for a, b in zip(x, y)]
    n = math.sqrt(sum(v * v for v in y))
    y = [v / n for v in y]
    z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]
    return [x + [m[0][3]], y + [m[1][3]], z + [m[2][3]], [0.0, 0.0, 0.0, 1.0]]


def read_npy(data, path):
    """A C-order little-endian uint16 2-D array from the bytes of an .npy file."""
    if data[:6] != b"\x93NUMPY":
        fail(path, "data.npy", "a NumPy .npy array")
    major = data[6]
    header_length = struct.unpack("<H", data[8:10])[0] if major == 1 else struct.unpack("<I", data[8:12])[0]
    start = 10 if major == 1 else 12
    header = data[start:start + header_length].decode("latin1")
    try:
        meta = eval(header, {"__builtins__": {}}, {"False": False, "True": True})  # a Python dict literal
    except Exception:  # noqa: BLE001 - any parse failure is bad input
        fail(path, "data.npy", "an .npy header")
    if meta.get("descr") != "<u2" or meta.get("fortran_order") or len(meta.get("shape", ())) != 2:
        fail(path, "data.npy", "a C-order '<u2' 2-D array (got %s)" % header.strip())
    height, width = meta["shape"]
    values = array.array("H")
    values.frombytes(data[start + header_length:start + header_length + 2 * width * height])
    if sys.byteorder != "little":
        values.byteswap()
    return width, height, values


def write_png16(path, width, height, values):
    """A 16-bit grey-scale PNG (big-endian samples, filter 0), written to a temporary name first."""
    samples = array.array("H", values)
    if sys.byteorder == "little":
        samples.byteswap()
    raw = samples.tobytes()
    row = 2 * width
    payload = b"".join(b"\x00" + raw[r * row:(r + 1) * row] for r in range(height))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 16, 0, 0, 0, 0)) +
           chunk(b"IDAT", zlib.compress(payload, 6)) + chunk(b"IEND", b""))
    write_atomically(path, png)


def write_atomically(path, data):
    folder = os.path.dirname(path)
    os.makedirs(folder, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp.", dir=folder)
    with os.fdopen(handle, "wb") as stream:
        stream.write(data if isinstance(data, bytes) else data.encode())
    os.replace(temporary, path)


def per_image_json(entries):
    """One image id per line, as bop_toolkit writes its scene files."""
    lines = ['  "%d": %s' % (key, json.dumps(entries[key])) for key in sorted(entries)]
    return "{\n" + ",\n".join(lines) + "\n}\n"


def read_obj(path):
    """Vertices (metres) and triangles (fans of the polygons) of a Wavefront OBJ."""
    vertices, triangles = [], []
    with open(path) as stream:
        for number, line in enumerate(stream, 1):
            words = line.split()
            if not words:
                continue
            if words[0] == "v":
                vertices.append([float(x) for x in words[1:4]])
            elif words[0] == "f":
                indices = []
                for word in words[1:]:
                    index = int(word.split("/")[0])
                    indices.append(index - 1 if index > 0 else len(vertices) + index)
                for k in range(1, len(indices) - 1):
                    triangles.append((indices[0], indices[k], indices[k + 1]))
    if not vertices or not triangles:
        fail(path, "", "an OBJ mesh with vertices and faces")
    for triangle in triangles:
        if max(triangle) >= len(vertices) or min(triangle) < 0:
            fail(path, "f", "face indices of existing vertices")
    return vertices, triangles


def subdivided(vertices, triangles, minimum=1000):
    """Splits every triangle into four at its edge midpoints until there are `minimum` vertices.

    The surface is unchanged (flat subdivision); it only gives the evaluation enough model points
    (BOP's errors average over the model's vertices: the 8 corners of the cube would be a coarse
    ADD-S)."""
    vertices = [list(v) for v in vertices]
    while len(vertices) < minimum:
        midpoint = {}

        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                midpoint[key] = len(vertices)
                vertices.append([(x + y) / 2 for x, y in zip(vertices[a], vertices[b])])
            return midpoint[key]

        finer = []
        for a, b, c in triangles:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            finer += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        triangles = finer
    return vertices, triangles


def diameter(points):
    """The exact largest distance between two points, pruned by the triangle inequality."""
    centre = [(min(p[i] for p in points) + max(p[i] for p in points)) / 2 for i in range(3)]
    radius = [math.dist(p, centre) for p in points]
    reach = max(radius)
    # A good lower bound first: farthest point from the farthest point from the centre.
    a = points[radius.index(reach)]
    best = max(math.dist(a, q) for q in points)
    candidates = [p for p, r in zip(points, radius) if r + reach >= best]
    for i, p in enumerate(candidates):
        for q in candidates[i + 1:]:
            d = math.dist(p, q)
            if d > best:
                best = d
    return best


def write_model(vertices_m, triangles, path):
    mm = [[1000.0 * v for v in vertex] for vertex in vertices_m]
    lines = ["ply", "format ascii 1.0", "comment converted by rrbench scripts/visp_rbt_to_bop.py (millimetres)",
             "element vertex %d" % len(mm), "property float x", "property float y", "property float z",
             "element face %d" % len(triangles), "property list uchar int vertex_indices", "end_header"]
    lines += ["%.6f %.6f %.6f" % tuple(v) for v in mm]
    lines += ["3 %d %d %d" % t for t in triangles]
    write_atomically(path, "\n".join(lines) + "\n")
    lo = [min(v[i] for v in mm) for i in range(3)]
    hi = [max(v[i] for v in mm) for i in range(3)]
    return {"diameter": diameter(mm), "min_x": lo[0], "min_y": lo[1], "min_z": lo[2],
            "size_x": hi[0] - lo[0], "size_y": hi[1] - lo[1], "size_z": hi[2] - lo[2]}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--visp-images", required=True, help="a checkout of github.com/lagadic/visp-images")
    parser.add_argument("--out", required=True, help="BOP dataset folder to write (models/, test/000001/)")
    parser.add_argument("--scene-id", type=int, default=1, help="scene id of the sequence (default 1)")
    args = parser.parse_args()

    rbt = os.path.join(args.visp_images, "rbt")
    sequence = os.path.join(rbt, "sequence")
    camera_path = os.path.join(sequence, "cam.json")
    camera = read_json(camera_path)
    for key in ("w", "h", "px", "py", "u0", "v0", "depthScale"):
        if not isinstance(camera.get(key), (int, float)):
            fail(camera_path, key, "a number")
    if camera.get("model") != "perspectiveProjWithoutDistortion":
        fail(camera_path, "model", "perspectiveProjWithoutDistortion (BOP's pinhole camera)")
    width, height = int(camera["w"]), int(camera["h"])
    depth_unit_mm = 1000.0 * camera["depthScale"]  # depth value * depthScale = metres

    tags_path = os.path.join(sequence, "apriltag_data.json")
    grid = read_json(tags_path).get("grid")
    if not isinstance(grid, list) or not grid:
        fail(tags_path, "grid", "a list of camera-from-board 4x4 matrices, one per frame")
    cam_from_board = [matrix4(m, tags_path, "grid[%d]" % i) for i, m in enumerate(grid)]
    board_from_cam0 = inverse_rigid(cam_from_board[0])

    out = args.out
    scene_dir = os.path.join(out, "test", "%06d" % args.scene_id)
    models_info = {}
    board_from_obj = {}
    for name, obj_id in OBJECTS:
        init_path = os.path.join(sequence, "init", name + ".json")
        board_from_obj[obj_id] = multiply(board_from_cam0, matrix4(read_json(init_path), init_path, ""))
        vertices, triangles = subdivided(*read_obj(os.path.join(rbt, "models", name, name + ".obj")))
        models_info[str(obj_id)] = write_model(vertices, triangles,
                                               os.path.join(out, "models", "obj_%06d.ply" % obj_id))
        sys.stderr.write("model %s: obj_id %d, %d vertices, diameter %.1f mm\n" %
                         (name, obj_id, len(vertices), models_info[str(obj_id)]["diameter"]))
    write_atomically(os.path.join(out, "models", "models_info.json"),
                     json.dumps(models_info, indent=2, sort_keys=True) + "\n")

    k = [camera["px"], 0.0, camera["u0"], 0.0, camera["py"], camera["v0"], 0.0, 0.0, 1.0]
    cameras, gts = {}, {}
    for frame, board in enumerate(cam_from_board):
        rgb = os.path.join(sequence, "color_image_%04d.png" % frame)
        depth = os.path.join(sequence, "depth_image_%04d.npz" % frame)
        if not os.path.exists(rgb):
            fail(rgb, "", "the colour image of frame %d (grid has %d frames)" % (frame, len(cam_from_board)))
        os.makedirs(os.path.join(scene_dir, "rgb"), exist_ok=True)
        shutil.copyfile(rgb, os.path.join(scene_dir, "rgb", "%06d.png" % frame))
        try:
            with zipfile.ZipFile(depth) as archive:
                depth_width, depth_height, values = read_npy(archive.read("data.npy"), depth)
        except (OSError, KeyError, zipfile.BadZipFile) as error:
            fail(depth, "data.npy", "a NumPy .npz with data.npy (%s)" % error)
        if (depth_width, depth_height) != (width, height):
            fail(depth, "data.npy", "%dx%d pixels as cam.json says" % (width, height))
        write_png16(os.path.join(scene_dir, "depth", "%06d.png" % frame), width, height, values)
        cameras[frame] = {"cam_K": k, "depth_scale": depth_unit_mm, "width": width, "height": height}
        entries = []
        for _, obj_id in OBJECTS:
            pose = orthonormalised(multiply(board, board_from_obj[obj_id]))
            entries.append({"obj_id": obj_id,
                            "cam_R_m2c": [pose[i][j] for i in range(3) for j in range(3)],
                            "cam_t_m2c": [1000.0 * pose[i][3] for i in range(3)]})
        gts[frame] = entries
    write_atomically(os.path.join(scene_dir, "scene_camera.json"), per_image_json(cameras))
    write_atomically(os.path.join(scene_dir, "scene_gt.json"), per_image_json(gts))
    write_atomically(os.path.join(out, "camera.json"),
                     json.dumps({"cx": camera["u0"], "cy": camera["v0"], "fx": camera["px"], "fy": camera["py"],
                                 "width": width, "height": height, "depth_scale": depth_unit_mm}, indent=2) + "\n")
    sys.stderr.write("wrote %d frames of 2 objects into %s\n" % (len(cam_from_board), scene_dir))


if __name__ == "__main__":
    main()
