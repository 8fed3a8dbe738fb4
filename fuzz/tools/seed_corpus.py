#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (fuzz/corpus/NAME/seed-*) from the repository's
fixtures and examples, plus small hand-written inputs. libFuzzer's minimised additions
(`cargo fuzz cmin`) are kept next to them. Run from anywhere: python3 fuzz/tools/seed_corpus.py
"""
import json
import math
import random
import struct
from pathlib import Path

FUZZ = Path(__file__).resolve().parent.parent
ROOT = FUZZ.parent
FIX = ROOT / "tests" / "fixtures"


def put(target, name, data):
    d = FUZZ / "corpus" / target
    d.mkdir(parents=True, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    (d / f"seed-{name}").write_bytes(data)


# Text formats, as files.
for name, path in [
    ("boxes", "robots/boxes/boxes.urdf"),
    ("empty", "robots/empty.urdf"),
    ("panda", "robots/panda/panda_description/urdf/panda.urdf"),
    ("rm65", "robots/rm65/rm_description/urdf/rm_65.urdf"),
    ("ur5", "ur5/ur5_robot.urdf"),
]:
    put("urdf", name, (FIX / path).read_bytes())
srdf = (FIX / "mbm/ur5.srdf").read_text()
put("srdf", "ur5", srdf)
put("srdf", "small", '<robot name="ur5"><disable_collisions link1="base_link" link2="shoulder_link" '
    'reason="Adjacent"/><disable_collisions link1="forearm_link" link2="wrist_1_link" '
    'reason="Never"/></robot>\n')
put("dh_toml", "rm65", (ROOT / "examples/rm65.toml").read_bytes())
put("dh_toml", "standard", '''name = "arm"
convention = "standard"
[[joint]]
a = 0.0
alpha = 1.5707963267948966
d = 0.1625
type = "continuous"
mass = 3.7
com = [0.0, -0.02, 0.0]
inertia = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0]
radius = 0.05
[[joint]]
a = -0.425
alpha = 0.0
d = 0.0
type = "prismatic"
lower = -0.5
upper = 0.5
velocity = 1.0
effort = 100.0
[flange]
xyz = [0.0, 0.0, 0.107]
[tool]
xyz = [0.0, 0.0, 0.1]
rpy = [0.0, 0.0, 1.0]
''')
put("mbm_scene", "table_pick", (ROOT / "examples/mbm_table_pick_0.json").read_bytes())
put("mbm_scene", "all_kinds", json.dumps({
    "box": [{"name": "b", "half_extents": [0.1, 0.2, 0.3], "position": [0.5, 0, 0.2],
             "orientation_quat_xyzw": [0, 0, 0, 1]}],
    "cylinder": [{"radius": 0.05, "length": 0.3, "position": [0, 0.5, 0.2],
                  "orientation_quat_xyzw": [0, 0.7071, 0, 0.7071]}],
    "sphere": [{"radius": 0.1, "position": [0, 0, 1]}],
    "mesh": [{"file": "box12.stl", "scale": [1, 2, 1], "position": [1, 1, 1],
              "orientation_quat_xyzw": [0, 0, 0, 1]}],
}))

problems = json.loads((FIX / "mbm/ur5_problems.json").read_text())
for scene in ["table_pick", "bookshelf_small"]:
    small = {"robot": problems["robot"], "joints": problems["joints"],
             "problems": {scene: problems["problems"][scene][:1]}}
    put("mbm_problems", scene, b"\x00" + json.dumps(small).encode())

# --cases: a selector byte for the robot (0 ur5e, 1 panda, 2 rm65) and one for the command.
q6 = [0.1, -0.5, 0.3, 0.2, 0.4, -0.1]
q7 = [0.1, -0.5, 0.3, -1.5, 0.4, 1.2, 0.3]
put("cases", "fk", b"\x00\x00" + json.dumps([{"q": q6}, {"q": q6, "frame": "flange"}]).encode())
put("cases", "jacobian", b"\x01\x01" + json.dumps([{"q": q7, "reference": "world"}]).encode())
put("cases", "ik", b"\x00\x02" + json.dumps([
    {"pose": [0.4, 0.1, 0.3, 0, 1, 0, 0]},
    {"matrix": [[1, 0, 0, 0.3], [0, 1, 0, 0.2], [0, 0, 1, 0.4], [0, 0, 0, 1]], "seed": q6}]).encode())
put("cases", "dynamics", b"\x02\x03\x00" + json.dumps([
    {"q": q6, "v": q6, "a": q6}, {"q": q6, "tau": q6, "wrench": [1, 0, 0, 0, 0, 1]}]).encode())
cases = json.loads((FIX / "collision_cases.json").read_text())
small_meshes = {k: v for k, v in cases["meshes"].items() if k in ("box12", "ball80", "plate12")}
small = {"meshes": small_meshes}
for key, value in cases.items():
    if isinstance(value, list):
        small[key] = [c for c in value
                      if all(not isinstance(c.get(s), str) or c[s] in small_meshes
                             for s in ("A", "B"))][:2]
put("cases", "collide", b"\x00\x04" + json.dumps(small).encode())

# Meshes: a scale byte (3: unit), then the file.
put("mesh_stl", "binary_box", b"\x03" + (FIX / "meshes/box12.stl").read_bytes())
put("mesh_stl", "ascii_tetra", b"\x03" + b"""solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 1 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 1 0 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
endsolid tetra
""")
put("mesh_obj", "cube", b"\x03" + b"""mtllib cube.mtl
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vn 0 0 1
vt 0 0
usemtl red
f 1 3 2
f 1 4 3
f 5/1/1 6/1/1 7/1/1 8/1/1
f -1 -2 -3
g side
s off
f 1 2 6 5
""")
put("mesh_dae", "triangle", b"\x03" + b"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g">
      <mesh>
        <source id="g-pos">
          <float_array id="g-pos-array" count="12">0 0 0 1 0 0 0 1 0 0 0 1</float_array>
          <technique_common>
            <accessor source="#g-pos-array" count="4" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="g-vtx"><input semantic="POSITION" source="#g-pos"/></vertices>
        <triangles count="2">
          <input semantic="VERTEX" source="#g-vtx" offset="0"/>
          <p>0 1 2 0 3 1</p>
        </triangles>
        <polylist count="1">
          <input semantic="VERTEX" source="#g-vtx" offset="0"/>
          <vcount>4</vcount>
          <p>0 1 2 3</p>
        </polylist>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="s">
      <node id="n"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
        <instance_geometry url="#g"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""")

# Hand-eye: an options byte (method, --robust, --eye-to-hand), then the file.
csv = (ROOT / "examples/hand_eye_poses.csv").read_text().splitlines()
put("hand_eye_csv", "example", b"\x04" + ("\n".join(csv[:9]) + "\n").encode())


def matrix(row):
    x, y, z, w, qx, qy, qz = row
    n = math.sqrt(w * w + qx * qx + qy * qy + qz * qz)
    w, qx, qy, qz = w / n, qx / n, qy / n, qz / n
    r = [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - w * qz), 2 * (qx * qz + w * qy)],
         [2 * (qx * qy + w * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - w * qx)],
         [2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx), 1 - 2 * (qx * qx + qy * qy)]]
    return [r[0] + [x], r[1] + [y], r[2] + [z], [0, 0, 0, 1]]


rows = [[float(v) for v in line.split(",")] for line in csv[1:9]]
doc = {"gripper2base": [matrix(r[:7]) for r in rows],
       "target2cam": [sum(matrix(r[7:]), []) for r in rows]}
put("hand_eye_json", "example", b"\x04" + json.dumps(doc).encode())

# Waypoints: a method byte and a rate byte, then the file.
wp = {"waypoints": [[0, 0, 0], [0.5, -0.5, 0.8], [1, -1, 1.2]],
      "v_max": [1, 1, 1], "a_max": [2, 2, 2], "j_max": [10, 10, 10]}
put("waypoints", "optimal", b"\x05\x00" + json.dumps(wp).encode())
put("waypoints", "scurve", b"\x06\x01" + json.dumps(wp).encode())
put("waypoints", "clamped", b"\x01\x00" + json.dumps(
    {"waypoints": [[0, 0], [1, 2], [2, 0]], "times": [0, 1, 3], "v0": [0, 1], "v1": [0, 0]}).encode())
put("waypoints", "quintic", b"\x03\x00" + json.dumps(
    {"waypoints": [[0], [1]], "times": [0, 2], "v0": [0], "a0": [0], "v1": [0], "a1": [0]}).encode())
put("waypoints", "quartic", b"\x04\x00" + json.dumps(
    {"waypoints": [[0, 1], [1, 0], [2, 2]], "times": [0, 1, 2]}).encode())
put("waypoints", "control_points", b"\x02\x00" + json.dumps(
    {"waypoints": [[0, 1], [1, 0], [2, 2], [3, 1]]}).encode())


# Numeric targets: model byte, then floats (tag 1: a 16-bit fixed-point value within ±32).
def floats(values):
    out = b""
    for v in values:
        out += b"\x01" + struct.pack("<h", max(-32768, min(32767, int(round(v * 1024)))))
    return out


rng = random.Random(27)
for model in range(5):
    n = 7 if model == 1 else (12 if model == 4 else 6)
    vals = [rng.uniform(-2, 2) for _ in range(3 * n)]
    # kinematics: model, length byte (2: nv) before each vector, frame (u16), reference.
    k = bytes([model])
    for i in range(3):
        k += b"\x02" + floats(vals[i * n:(i + 1) * n])
    k += struct.pack("<H", 3 + model) + b"\x02"
    put("kinematics", f"model{model}", k)
    d = bytes([model])
    for i in range(3):
        d += b"\x02" + floats(vals[i * n:(i + 1) * n])
    d += b"\x02" + floats([rng.uniform(-5, 5) for _ in range(6 * n)])
    put("dynamics", f"model{model}", d)
for model, frame in [(0, 7), (1, 9), (2, 8), (3, 10), (4, 5)]:
    n = 7 if model == 1 else (12 if model == 4 else 6)
    ik = bytes([model]) + struct.pack("<H", frame) + b"\x07" + b"\x02" + floats([0.1] * n)
    ik += b"\x01" + floats([0.3, 0.2, 0.4, 0.0, 1.0, 0.0, 0.0])
    put("ik", f"model{model}", ik)
# collision: shape kind byte + floats, twice, then poses, tolerance, motion, options.
for a, b in [(0, 1), (2, 3), (4, 5), (6, 7), (1, 7)]:
    def shape(kind):
        s = bytes([kind])
        if kind == 0:
            s += floats([0.2])
        elif kind == 1:
            s += floats([0.1, 0.2, 0.3])
        elif kind in (2, 3):
            s += floats([0.1, 0.4])
        elif kind == 4:
            s += b"\x04" + floats([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1])
        else:
            s += bytes([kind % 3])
        return s
    c = shape(a) + shape(b)
    c += floats([0, 0, 0, 1, 0, 0, 0]) + floats([0.3, 0.1, 0, 0.9, 0.1, 0.2, 0.3])
    c += floats([0.01]) + floats([1, 0, 0, 1, 0, 0, 0]) + floats([1e-3]) + struct.pack("<H", 100)
    put("collision", f"shapes{a}{b}", c)
# planning: robot byte, obstacle count and obstacles, start, goals, flags, planner, budget.
for robot in range(2):
    for planner in range(3):
        p = bytes([robot, 1, 0]) + floats([0.2, 0.2, 0.2, 0.6, 0.0, 0.4, 1, 0, 0, 0])
        p += b"\x02" + floats([0.0, -1.5, 1.5, 0.0, 0.0, 0.0])
        p += b"\x00" + b"\x02" + floats([1.0, -1.0, 1.0, 0.5, 0.5, 0.5])
        p += bytes([1 | 8, planner, 32]) + struct.pack("<Q", 7)
        put("planning", f"robot{robot}_planner{planner}", p)
