#!/usr/bin/env python3
"""FCL reference for the mesh UR5 (example-robot-data collision STLs, copied with the URDF to
tests/fixtures/ur5/): 1000 seeded random configurations, FK computed here from the URDF joint
origins (xyz/rpy) and axes; per configuration the collision flag and distance of every
non-adjacent link pair and the collision flag of every (link, obstacle) pair of the MBM
table_pick problem 0 scene, with the robot base at the MBM offset (z = 0.9144 m, yaw 1.57).
Writes tests/fixtures/ur5_mesh_fcl.json."""
import json
import os
import xml.etree.ElementTree as ET

import fcl
import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
FIX = os.path.join(ROOT, "tests", "fixtures")
JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
BASE = np.eye(4)
BASE[:3, :3] = Rotation.from_euler("z", 1.57).as_matrix()
BASE[2, 3] = 0.9144


def tf(xyz, rpy):
    M = np.eye(4)
    M[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()  # URDF rpy: R = Rz(y) Ry(p) Rx(r)
    M[:3, 3] = xyz
    return M


def vec(s, d):
    return [float(x) for x in s.split()] if s else d


def main():
    path = os.path.join(FIX, "ur5", "ur5_robot.urdf")
    root = ET.parse(path).getroot()
    links = [l.get("name") for l in root.findall("link")]
    geoms = {}
    for l in root.findall("link"):
        c = l.find("collision")
        if c is None:
            continue
        o = c.find("origin")
        origin = tf(vec(o.get("xyz") if o is not None else None, [0, 0, 0]), vec(o.get("rpy") if o is not None else None, [0, 0, 0]))
        mesh_el = c.find("geometry/mesh")
        if mesh_el is None:
            # The ee_link box as its 12 triangles: FCL's box-vs-mesh distance (GJK) differs from
            # the exact triangle distance by up to 1e-4 m here.
            mesh = trimesh.creation.box(extents=vec(c.find("geometry/box").get("size"), None))
        else:
            mesh = trimesh.load(os.path.join(FIX, "ur5", mesh_el.get("filename")), process=True)
        m = fcl.BVHModel()
        m.beginModel(len(mesh.vertices), len(mesh.faces))
        m.addSubModel(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, int))
        m.endModel()
        geoms[l.get("name")] = (m, origin)
    joints = []
    for j in root.findall("joint"):
        o = j.find("origin")
        a = j.find("axis")
        joints.append((j.get("type"), j.get("name"), j.find("parent").get("link"), j.find("child").get("link"),
                       tf(vec(o.get("xyz"), [0, 0, 0]), vec(o.get("rpy"), [0, 0, 0])),
                       np.array(vec(a.get("xyz") if a is not None else None, [1, 0, 0]))))
    children = {j[3] for j in joints}
    rootlink = [l for l in links if l not in children][0]

    def fk(q):
        poses = {rootlink: BASE.copy()}
        pending = list(joints)
        while pending:
            for j in list(pending):
                kind, name, parent, child, origin, axis = j
                if parent in poses:
                    M = poses[parent] @ origin
                    if kind != "fixed":
                        R = np.eye(4)
                        R[:3, :3] = Rotation.from_rotvec(axis / np.linalg.norm(axis) * q[JOINTS.index(name)]).as_matrix()
                        M = M @ R
                    poses[child] = M
                    pending.remove(j)
        return poses

    parent_of = {j[3]: j[2] for j in joints}

    def adjacent(a, b):
        return parent_of.get(a) == b or parent_of.get(b) == a

    glinks = [l for l in links if l in geoms]
    pairs = [(a, b) for i, a in enumerate(glinks) for b in glinks[i + 1:] if not adjacent(a, b)]
    problems = json.load(open(os.path.join(FIX, "mbm", "ur5_problems.json")))
    p = problems["problems"]["table_pick"][0]
    obstacles = []
    for b in p["box"]:
        obstacles.append((b["name"], fcl.Box(*[2 * h for h in b["half_extents"]]), b["position"], b["orientation_quat_xyzw"]))
    for c in p["cylinder"]:
        obstacles.append((c["name"], fcl.Cylinder(c["radius"], c["length"]), c["position"], c["orientation_quat_xyzw"]))
    obs = [(n, fcl.CollisionObject(g, fcl.Transform(Rotation.from_quat(q).as_matrix(), np.array(pos)))) for n, g, pos, q in obstacles]
    rng = np.random.default_rng(5)
    out = {"links": glinks, "self_pairs": pairs, "obstacles": [o[0] for o in obs], "cases": []}
    n_self = n_scene = 0
    for _ in range(1000):
        q = rng.uniform(-np.pi, np.pi, 6)
        poses = fk(q)
        objs = {l: fcl.CollisionObject(geoms[l][0], fcl.Transform((poses[l] @ geoms[l][1])[:3, :3], (poses[l] @ geoms[l][1])[:3, 3])) for l in glinks}
        self_hit, self_d = [], []
        for a, b in pairs:
            hit = fcl.collide(objs[a], objs[b], fcl.CollisionRequest(), fcl.CollisionResult()) > 0
            d = 0.0 if hit else fcl.distance(objs[a], objs[b], fcl.DistanceRequest(), fcl.DistanceResult())
            self_hit.append(hit)
            self_d.append(float(d))
            n_self += hit
        scene = []
        for l in glinks:
            for k, (n, o) in enumerate(obs):
                if fcl.collide(objs[l], o, fcl.CollisionRequest(), fcl.CollisionResult()) > 0:
                    scene.append([l, n])
        n_scene += len(scene) > 0
        out["cases"].append({"q": list(map(float, q)), "self_collision": self_hit, "self_distance": self_d, "scene_pairs": scene})
    print(f"{len(pairs)} self pairs; {n_self} colliding pair instances; {n_scene} configs touching the scene")
    with open(os.path.join(FIX, "ur5_mesh_fcl.json"), "w") as f:
        json.dump(out, f)


if __name__ == "__main__":
    main()
