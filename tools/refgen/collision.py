#!/usr/bin/env python3
"""Generate collision reference fixtures from FCL (python-fcl) and coal.

Writes tests/fixtures/meshes/*.stl (made with trimesh) and tests/fixtures/collision_cases.json:
  meshes:      {name: {"file", "triangles"}}
  discrete:    [{"name", "A", "B", "pose_A", "pose_B", "collision", "distance",
                 "closest_points", "coal_distance", "fcl_contacts"}]   mesh pairs
  primitives:  [{"name", "A", "B", "pose_A", "pose_B", "collision", "distance"}]  convex
               primitives; distance is coal's signed distance (negative = penetration)
  continuous:  [{"name", "A", "B", "A_start", "A_end", "pose_B", "time_of_contact"}]
Poses are 4x4 row-major. FCL's continuousCollide returns no hit on mesh cases, so times of
contact come from a conservative-advancement reference on FCL distances, refined by bisection.

Run: python3 -m venv /work/venv-fcl && /work/venv-fcl/bin/pip install python-fcl coal trimesh numpy scipy
     /work/venv-fcl/bin/python tools/refgen/collision.py
"""
import json
import os

import coal
import fcl
import numpy as np
import trimesh
from scipy.spatial.transform import Rotation, Slerp

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
FIX = os.path.join(ROOT, "tests", "fixtures")
MESH_DIR = os.path.join(FIX, "meshes")


def make_meshes():
    m = {
        "box12": trimesh.creation.box(extents=[0.2, 0.3, 0.4]),
        "ball80": trimesh.creation.icosphere(subdivisions=1, radius=0.05),
        "sphere1280": trimesh.creation.icosphere(subdivisions=3, radius=0.15),
        "plate12": trimesh.creation.box(extents=[0.6, 0.6, 0.002]),
        "torus1k": trimesh.creation.torus(major_radius=0.3, minor_radius=0.06,
                                          major_sections=32, minor_sections=16),
        "torus10k": trimesh.creation.torus(major_radius=0.3, minor_radius=0.06,
                                           major_sections=100, minor_sections=50),
        "capsule": trimesh.creation.capsule(height=0.3, radius=0.05, count=[16, 16]),
    }
    os.makedirs(MESH_DIR, exist_ok=True)
    out = {}
    for name, mesh in m.items():
        path = os.path.join(MESH_DIR, name + ".stl")
        mesh.export(path)
        # Reload from the STL so the reference sees exactly the float32 vertices Rust loads.
        loaded = trimesh.load(path, process=True)
        out[name] = loaded
    return out


def T(xyz=(0, 0, 0), rotvec=(0, 0, 0)):
    M = np.eye(4)
    M[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    M[:3, 3] = xyz
    return M


def fcl_bvh(mesh):
    m = fcl.BVHModel()
    m.beginModel(len(mesh.vertices), len(mesh.faces))
    m.addSubModel(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, int))
    m.endModel()
    return m


def coal_bvh(mesh):
    m = coal.BVHModelOBBRSS()
    m.beginModel(len(mesh.faces), len(mesh.vertices))
    m.addVertices(np.asarray(mesh.vertices, float))
    m.addTriangles(np.asarray(mesh.faces, dtype=np.int64))
    m.endModel()
    return m


def fcl_obj(geom, M):
    return fcl.CollisionObject(geom, fcl.Transform(M[:3, :3], M[:3, 3]))


def coal_tf(M):
    return coal.Transform3s(M[:3, :3].copy(), M[:3, 3].copy())


def fcl_query(ga, Ma, gb, Mb):
    oa, ob = fcl_obj(ga, Ma), fcl_obj(gb, Mb)
    creq = fcl.CollisionRequest(num_max_contacts=100000, enable_contact=True)
    cres = fcl.CollisionResult()
    n = fcl.collide(oa, ob, creq, cres)
    dreq = fcl.DistanceRequest(enable_nearest_points=True)
    dres = fcl.DistanceResult()
    d = fcl.distance(oa, ob, dreq, dres)
    return n > 0, len(cres.contacts), float(d), [list(map(float, p)) for p in dres.nearest_points]


def coal_query(ga, Ma, gb, Mb):
    creq = coal.CollisionRequest()
    cres = coal.CollisionResult()
    hit = coal.collide(ga, coal_tf(Ma), gb, coal_tf(Mb), creq, cres) > 0
    dreq = coal.DistanceRequest()
    dres = coal.DistanceResult()
    coal.distance(ga, coal_tf(Ma), gb, coal_tf(Mb), dreq, dres)
    return hit, float(dres.min_distance), [list(dres.getNearestPoint1()), list(dres.getNearestPoint2())]


def rows(M):
    return [list(map(float, r)) for r in M]


def discrete_cases():
    s, h = 0.3, 0.06  # torus major / minor radius
    return [
        ("box_box_overlap", "box12", "box12", T(), T((0.15, 0.1, 0.05), (0.1, 0.2, 0.3))),
        ("box_box_separated", "box12", "box12", T(), T((0.5, 0.0, 0.0))),
        ("box_box_touching_gap", "box12", "box12", T(), T((0.2 + 1e-5, 0, 0))),
        ("box_box_tilted_separated", "box12", "box12", T((0, 0, 0), (0.5, 0.4, 0.3)),
         T((0.45, 0.2, 0.1), (0.785, 0.785, 0))),
        ("box_box_tilted_overlap", "box12", "box12", T((0, 0, 0), (0.5, 0.4, 0.3)),
         T((0.22, 0.1, 0.1), (0.785, 0.785, 0))),
        ("sphere_sphere_separated", "sphere1280", "sphere1280", T(), T((0.35, 0.05, 0))),
        ("sphere_sphere_overlap", "sphere1280", "sphere1280", T(), T((0.25, 0.05, 0))),
        ("ball_in_torus_hole", "torus1k", "ball80", T(), T((0.02, 0.01, 0.0))),
        ("ball_in_torus10k_hole_tilted", "torus10k", "ball80", T((0, 0, 0), (0.3, 0.2, 0)),
         T((0.05, 0.0, 0.01))),
        ("ball_touching_torus_tube", "torus1k", "ball80", T(), T((s - h - 0.05 + 0.004, 0, 0))),
        ("tori_interlocked_free", "torus1k", "torus1k", T(),
         T((s, 0, 0), (np.pi / 2, 0, 0))),
        ("tori_interlocked_tilted_free", "torus1k", "torus1k", T((0, 0, 0), (0.2, 0.1, 0)),
         T((s * 0.98, 0.01, 0.02), (np.pi / 2 + 0.3, 0.2, 0))),
        ("tori_interlocked_overlapping", "torus1k", "torus1k", T(),
         T((s + 0.2, 0, 0), (np.pi / 2, 0, 0))),
        ("tori_interlocked_near_touching", "torus1k", "torus1k", T(),
         T((s + 0.175, 0, 0), (np.pi / 2, 0, 0))),
        ("tori10k_interlocked_free", "torus10k", "torus10k", T(),
         T((s, 0, 0), (np.pi / 2, 0, 0))),
        ("tori10k_interlocked_tilted", "torus10k", "torus10k", T((0, 0, 0), (0.7, 0.3, 0.1)),
         T((0.25, 0.05, 0.03), (np.pi / 2 + 0.5, 0.4, 0.2))),
        ("tori10k_1k_overlap", "torus10k", "torus1k", T(), T((0.1, 0.05, 0.02), (0.3, 0, 0))),
        ("tori10k_1k_separated_stacked", "torus10k", "torus1k", T(), T((0.02, 0.01, 0.2), (0.05, 0, 0))),
        ("torus10k_box_tilted", "torus10k", "box12", T((0, 0, 0), (0.4, 0.4, 0)),
         T((0.3, 0.1, 0.25), (0.3, 0.9, 0.1))),
        ("plate_ball_above", "plate12", "ball80", T(), T((0.1, 0.1, 0.06))),
        ("plate_ball_crossing", "plate12", "ball80", T(), T((0.1, 0.1, 0.02))),
        ("capsule_torus_through_hole", "torus1k", "capsule", T(), T((0.0, 0.0, 0.0), (0.1, 0, 0))),
        ("capsule_torus_overlap", "torus1k", "capsule", T(), T((0.3, 0.0, 0.0), (0.0, 0.3, 0))),
        ("sphere_box_separated_tilted", "sphere1280", "box12", T((0.1, 0, 0)),
         T((0.447, 0.0, 0.0), (0.0, 0.0, 0.6))),
        ("ball_inside_sphere_no_surface_contact", "sphere1280", "ball80", T(), T((0.03, 0.02, 0.01))),
    ]


def primitive_shapes():
    return {
        "box": ({"type": "box", "half_extents": [0.1, 0.15, 0.2]}, lambda: (fcl.Box(0.2, 0.3, 0.4), coal.Box(0.2, 0.3, 0.4))),
        "sphere": ({"type": "sphere", "radius": 0.1}, lambda: (fcl.Sphere(0.1), coal.Sphere(0.1))),
        "cylinder": ({"type": "cylinder", "radius": 0.08, "length": 0.3}, lambda: (fcl.Cylinder(0.08, 0.3), coal.Cylinder(0.08, 0.3))),
        "capsule": ({"type": "capsule", "radius": 0.05, "length": 0.25}, lambda: (fcl.Capsule(0.05, 0.25), coal.Capsule(0.05, 0.25))),
    }


def primitive_cases():
    return [
        ("prim_box_sphere_separated", "box", "sphere", T(), T((0.3, 0.05, 0.0))),
        ("prim_box_sphere_penetrating", "box", "sphere", T(), T((0.17, 0.0, 0.0))),
        ("prim_box_box_tilted", "box", "box", T((0, 0, 0), (0.2, 0.3, 0.1)), T((0.4, 0.1, 0.0), (0.7, 0.1, 0.5))),
        ("prim_box_box_penetrating", "box", "box", T(), T((0.15, 0.0, 0.0), (0.0, 0.0, 0.2))),
        ("prim_cylinder_capsule_separated", "cylinder", "capsule", T(), T((0.3, 0.0, 0.1), (0.5, 0.0, 0.0))),
        ("prim_cylinder_sphere_penetrating", "cylinder", "sphere", T(), T((0.0, 0.15, 0.0))),
        ("prim_capsule_capsule_skew", "capsule", "capsule", T(), T((0.0, 0.2, 0.0), (np.pi / 2, 0.0, 0.0))),
        ("prim_sphere_sphere_penetrating", "sphere", "sphere", T(), T((0.15, 0.0, 0.0))),
    ]


def interp(Ma, Mb, t):
    R0 = Rotation.from_matrix(Ma[:3, :3])
    R1 = Rotation.from_matrix(Mb[:3, :3])
    rel = (R0.inv() * R1).as_rotvec()
    M = np.eye(4)
    M[:3, :3] = (R0 * Rotation.from_rotvec(t * rel)).as_matrix()
    M[:3, 3] = (1 - t) * Ma[:3, 3] + t * Mb[:3, 3]
    return M


def reference_toc(ga, mesh_a, gb, Ms, Me, Mb, tol=1e-9):
    """Conservative advancement on FCL distances, then bisection between the last free time and
    the first colliding one (if CA stopped with d <= tol the contact time is that t)."""
    radius = float(np.max(np.linalg.norm(mesh_a.vertices, axis=1)))
    theta = np.linalg.norm((Rotation.from_matrix(Ms[:3, :3]).inv() * Rotation.from_matrix(Me[:3, :3])).as_rotvec())
    speed = np.linalg.norm(Me[:3, 3] - Ms[:3, 3]) + theta * radius

    def dist(t):
        Ma = interp(Ms, Me, t)
        oa, ob = fcl_obj(ga, Ma), fcl_obj(gb, Mb)
        hit = fcl.collide(oa, ob, fcl.CollisionRequest(), fcl.CollisionResult()) > 0
        if hit:
            return 0.0
        return fcl.distance(oa, ob, fcl.DistanceRequest(), fcl.DistanceResult())

    t = 0.0
    for _ in range(100000):
        d = dist(t)
        if d <= tol:
            return t
        t += d / speed
        if t > 1.0:
            return None
    raise RuntimeError("reference CA did not converge")


def continuous_cases():
    return [
        ("ball_tunnels_through_plate", "ball80", "plate12", T((0.1, 0.1, 0.3)), T((0.1, 0.1, -0.3)), T()),
        ("ball_misses_plate", "ball80", "plate12", T((0.5, 0.5, 0.3)), T((0.5, 0.5, -0.3)), T()),
        ("ball_rotating_into_box", "ball80", "box12", T((0.4, 0.0, 0.0)), T((-0.4, 0.1, 0.0), (0, 0, 1.0)), T()),
        ("box_swing_into_box", "box12", "box12", T((0.0, 0.0, 0.0)), T((0.0, 0.0, 0.0), (0, 0, 3.0)), T((0.27, 0.0, 0.0))),
        ("torus_slides_into_torus", "torus1k", "torus1k", T((0.9, 0, 0), (np.pi / 2, 0, 0)),
         T((0.3, 0, 0.0), (np.pi / 2, 0, 0)), T()),
        ("torus10k_slides_into_torus10k", "torus10k", "torus10k", T((0.9, 0, 0), (np.pi / 2, 0, 0)),
         T((0.3, 0, 0.0), (np.pi / 2, 0, 0)), T()),
        ("ball_through_torus_hole_free", "ball80", "torus1k", T((0, 0, 0.3)), T((0, 0, -0.3)), T()),
        ("capsule_slides_into_torus10k", "capsule", "torus10k", T((0.3, 0.0, 0.4)), T((0.0, 0.0, -0.35), (0.4, 0, 0)), T()),
    ]


def main():
    meshes = make_meshes()
    fcl_g = {k: fcl_bvh(v) for k, v in meshes.items()}
    coal_g = {k: coal_bvh(v) for k, v in meshes.items()}
    out = {"meshes": {k: {"file": "meshes/" + k + ".stl", "triangles": int(len(v.faces))} for k, v in meshes.items()},
           "discrete": [], "primitives": [], "continuous": []}
    for name, a, b, Ma, Mb in discrete_cases():
        hit, ncon, d, pts = fcl_query(fcl_g[a], Ma, fcl_g[b], Mb)
        chit, cd, cpts = coal_query(coal_g[a], Ma, coal_g[b], Mb)
        assert hit == chit, (name, hit, chit)
        if not hit:
            assert abs(d - cd) < 1e-6, (name, d, cd)
        out["discrete"].append({"name": name, "A": a, "B": b, "pose_A": rows(Ma), "pose_B": rows(Mb),
                                "collision": hit, "distance": 0.0 if hit else d,
                                "closest_points": None if hit else pts, "coal_distance": cd,
                                "fcl_contacts": ncon})
        print(f"{name:40s} hit={hit} d={d:.9f} coal={cd:.9f} contacts={ncon}")
    prims = primitive_shapes()
    for name, a, b, Ma, Mb in primitive_cases():
        (spec_a, mk_a), (spec_b, mk_b) = prims[a], prims[b]
        fa, ca = mk_a()
        fb, cb = mk_b()
        hit, _, d, pts = fcl_query(fa, Ma, fb, Mb)
        chit, cd, cpts = coal_query(ca, Ma, cb, Mb)
        assert hit == chit, name
        out["primitives"].append({"name": name, "A": spec_a, "B": spec_b, "pose_A": rows(Ma), "pose_B": rows(Mb),
                                  "collision": hit, "distance": cd, "fcl_distance": d,
                                  "closest_points": None if hit else cpts})
        print(f"{name:40s} hit={hit} fcl_d={d:.9f} coal_signed={cd:.9f}")
    for name, a, b, Ms, Me, Mb in continuous_cases():
        for M in (Ms, Me):
            assert not fcl_query(fcl_g[a], M, fcl_g[b], Mb)[0], (name, "end pose in collision")
        toc = reference_toc(fcl_g[a], meshes[a], fcl_g[b], Ms, Me, Mb)
        out["continuous"].append({"name": name, "A": a, "B": b, "A_start": rows(Ms), "A_end": rows(Me),
                                  "pose_B": rows(Mb), "time_of_contact": toc})
        print(f"{name:40s} toc={toc}")
    with open(os.path.join(FIX, "collision_cases.json"), "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
