#!/usr/bin/env python3
"""Copy the UR5 and Panda URDFs (+ the collision meshes they reference) from example-robot-data
into tests/fixtures/robots/ so Rust tests need no Python.

Run: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/copy_robots.py

Layout written (package dir = tests/fixtures/robots/<robot>):
  tests/fixtures/robots/ur5/ur_description/urdf/ur5_robot.urdf
  tests/fixtures/robots/ur5/ur_description/meshes/ur5/collision/*.stl
  tests/fixtures/robots/panda/panda_description/urdf/panda.urdf
  tests/fixtures/robots/panda/panda_description/meshes/collision/*.stl
  tests/fixtures/robots/xarm7/xarm_description/urdf/xarm7.urdf (+ README.md; no meshes: the dynamics
  fixtures need none)
The only edit to the URDFs: mesh URIs "package://example-robot-data/robots/<pkg>/..." are rewritten
to "package://<pkg>/..." so they resolve with package dir = tests/fixtures/robots/<robot>.
Visual meshes (.dae) are NOT copied (6.4 MB for UR5, 11 MB for Panda); the URDFs still name them.
"""
import hashlib, os, re, shutil, sys

ERD = os.path.join(sys.prefix, "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}",
                   "site-packages", "cmeel.prefix", "share", "example-robot-data", "robots")
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "tests", "fixtures", "robots")

# (robot, package, URDF, copy the collision meshes)
ROBOTS = [("ur5", "ur_description", "urdf/ur5_robot.urdf", True),
          ("panda", "panda_description", "urdf/panda.urdf", True),
          ("xarm7", "xarm_description", "urdf/xarm7.urdf", False)]


def main(only=None):
    """Copies every robot, or those named in `only` (e.g. `copy_robots.py xarm7`)."""
    manifest = []
    for robot, pkg, rel, with_meshes in ROBOTS:
        if only and robot not in only:
            continue
        src_urdf = os.path.join(ERD, pkg, rel)
        raw = open(src_urdf, "rb").read()
        txt = raw.decode()
        prefix = f"package://example-robot-data/robots/{pkg}/"
        new = txt.replace(prefix, f"package://{pkg}/")
        dst_root = os.path.join(OUT, robot)
        if os.path.isdir(dst_root):
            shutil.rmtree(dst_root)
        dst_urdf = os.path.join(dst_root, pkg, rel)
        os.makedirs(os.path.dirname(dst_urdf))
        with open(dst_urdf, "w") as fh:
            fh.write(new)
        for extra in ("README.md", "LICENSE"):
            p = os.path.join(ERD, pkg, extra)
            if os.path.isfile(p):
                shutil.copy2(p, os.path.join(dst_root, pkg, extra))
        # collision meshes referenced by the URDF
        coll = re.findall(r"<collision>.*?</collision>", new, flags=re.S)
        meshes = sorted({m for c in coll for m in re.findall(r'filename="package://([^"]+)"', c)})
        if not with_meshes:
            meshes = []
        for m in meshes:
            assert m.startswith(pkg + "/"), m
            s = os.path.join(ERD, m)
            d = os.path.join(dst_root, m)
            os.makedirs(os.path.dirname(d), exist_ok=True)
            shutil.copy2(s, d)
        manifest.append((robot, src_urdf, hashlib.sha256(raw).hexdigest(),
                         hashlib.sha256(new.encode()).hexdigest(), meshes))
        print(f"{robot}: {dst_urdf} (orig sha256 {manifest[-1][2][:12]}, copy sha256 "
              f"{manifest[-1][3][:12]}), {len(meshes)} collision meshes", file=sys.stderr)
    return manifest


if __name__ == "__main__":
    main(sys.argv[1:])
