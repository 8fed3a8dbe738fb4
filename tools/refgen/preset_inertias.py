#!/usr/bin/env python3
"""Link inertias of the `rm65` and `panda` presets, re-expressed from the vendors' URDFs in the
presets' modified-DH link frames; prints the Rust constants of `crates/armkit/src/model/presets.rs`.

Run from the repo root (numpy only):

    P=~/.cache/armkit-pinbench/venv/bin/python
    $P tools/refgen/preset_inertias.py            # print the Rust constants
    $P tools/refgen/preset_inertias.py --check    # assert presets.rs holds exactly these constants

Sources:
- RM65: RealMan's `rm_description/urdf/rm_65.urdf` (RealManRobot/ros2_rm_robot, Apache-2.0),
  copied verbatim to tests/fixtures/robots/rm65/rm_description/urdf/rm_65.urdf.
- Panda: example-robot-data's `panda.urdf` (franka_ros, Apache-2.0) at
  tests/fixtures/robots/panda/panda_description/urdf/panda.urdf, chain cut at `panda_link8`.

Frame derivation (every step asserted below):
1. Each URDF joint i (revolute about its own +z) sits in the frame of the moving link before it at
   the placement P_i; the preset's modified-DH joint frame i sits in DH frame i-1 at
   M_i = RotX(alpha[i-1]) TransX(a[i-1]) RotZ(offset[i]) TransZ(d[i]). With the RM65's 1.5708
   literals snapped to pi/2, P_i == M_i to 1e-15 for every joint of both robots (the RM65's DH
   offsets of 90 deg on joints 2 and 3 are already in its URDF placements), so the URDF's q is the
   preset's q (no joint-zero offset to map) and URDF link frame i IS DH link frame i at every q.
   Unsnapped, the RM65 placements differ from exact DH by rotations of 3.67e-6 rad (pi/2 - 1.5708);
   the preset keeps the exact DH table (its kinematics fixtures) and identifies link frame i with
   the URDF's link i frame, i.e. the vendor's inertial data are taken as given in the link frames.
2. The link-to-DH rotation computed from the snapped chain is a signed permutation (here the
   identity); it is rounded to exact integers and applied: c_dh = R c_link + p, I_dh = R I R^T
   (inertial origins carry rpy, applied first). Values therefore appear verbatim from the URDFs.
3. Links hanging off a moving link by fixed joints are merged into it (parallel axis theorem). For
   the Panda the preset's tool frame is the flange, DH frame 7 * TransZ(0.107) = panda_link8 (the
   URDF's panda_joint8); the hand (panda_hand, fingers) lies beyond it, so the preset is the bare
   arm and the chain stops at panda_link8 (massless). Base links (fixed to the world) carry no
   joint and are not part of the fixed-base dynamics.
"""
from __future__ import annotations

import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
FIX = os.path.join(ROOT, "tests", "fixtures", "robots")
RM65_URDF = os.path.join(FIX, "rm65", "rm_description", "urdf", "rm_65.urdf")
PANDA_URDF = os.path.join(FIX, "panda", "panda_description", "urdf", "panda.urdf")
PRESETS_RS = os.path.join(ROOT, "crates", "armkit", "src", "model", "presets.rs")
DEG = math.pi / 180.0

# Modified-DH rows (a[i-1], alpha[i-1], d[i], offset[i]) as in presets.rs.
RM65_MDH = [
    (0.0, 0.0, 0.2405, 0.0),
    (0.0, 90 * DEG, 0.0, 90 * DEG),
    (0.256, 0.0, 0.0, 90 * DEG),
    (0.0, 90 * DEG, 0.210, 0.0),
    (0.0, -90 * DEG, 0.0, 0.0),
    (0.0, 90 * DEG, 0.144, 0.0),
]
PANDA_MDH = [
    (0.0, 0.0, 0.333, 0.0),
    (0.0, -math.pi / 2, 0.0, 0.0),
    (0.0, math.pi / 2, 0.316, 0.0),
    (0.0825, math.pi / 2, 0.0, 0.0),
    (-0.0825, -math.pi / 2, 0.384, 0.0),
    (0.0, math.pi / 2, 0.0, 0.0),
    (0.088, math.pi / 2, 0.0, 0.0),
]
PANDA_FLANGE = 0.107


def rotx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rotz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rpy(r, p, y):
    cp, sp = math.cos(p), math.sin(p)
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    return rotz(y) @ ry @ rotx(r)


def homogeneous(rot, p):
    t = np.eye(4)
    t[:3, :3] = rot
    t[:3, 3] = p
    return t


def origin(elem):
    o = elem.find("origin")
    if o is None:
        return np.eye(4)
    xyz = [float(v) for v in o.get("xyz", "0 0 0").split()]
    r = [float(v) for v in o.get("rpy", "0 0 0").split()]
    return homogeneous(rpy(*r), xyz)


def mdh(a, alpha, d, offset):
    """RotX(alpha) TransX(a) RotZ(offset) TransZ(d)."""
    return homogeneous(rotx(alpha), [a, 0, 0]) @ homogeneous(rotz(offset), [0, 0, 0]) @ homogeneous(
        np.eye(3), [0, 0, d])


def snap(text):
    """RealMan's 1.5708 literals as pi/2 (6 occurrences, all in joint rpy)."""
    assert text.count("1.5708") == 6
    return text.replace("1.5708", repr(math.pi / 2))


class Urdf:
    def __init__(self, text):
        root = ET.fromstring(text)
        self.links = {l.get("name"): l for l in root.findall("link")}
        self.joints = root.findall("joint")
        self.parent_joint = {j.find("child").get("link"): j for j in self.joints}
        self.children = {}
        for j in self.joints:
            self.children.setdefault(j.find("parent").get("link"), []).append(j)

    def chain(self, tip):
        """Moving joints root -> tip, each with its placement in the previous moving link's frame
        (fixed joints folded), and the fixed links hanging off each moving link up to `tip`."""
        names = [tip]
        while names[-1] in self.parent_joint:
            names.append(self.parent_joint[names[-1]].find("parent").get("link"))
        names.reverse()
        joints, pending = [], np.eye(4)
        for link in names[1:]:
            j = self.parent_joint[link]
            if j.get("type") == "fixed":
                pending = pending @ origin(j)
                continue
            axis = [float(v) for v in j.find("axis").get("xyz").split()]
            assert j.get("type") == "revolute" and axis == [0, 0, 1], j.get("name")
            joints.append({"name": j.get("name"), "placement": pending @ origin(j), "links": [(link, np.eye(4))]})
            pending = np.eye(4)
        # Fixed descendants of each moving link, restricted to the kept chain.
        for jt in joints:
            stack = list(jt["links"])
            while stack:
                link, t = stack.pop()
                for c in self.children.get(link, []):
                    child = c.find("child").get("link")
                    if c.get("type") == "fixed" and child in names:
                        entry = (child, t @ origin(c))
                        jt["links"].append(entry)
                        stack.append(entry)
        return joints

    def inertial(self, link):
        """(mass, CoM, inertia about the CoM) in the link frame, or None."""
        i = self.links[link].find("inertial")
        if i is None:
            return None
        m = float(i.find("mass").get("value"))
        t = origin(i)
        e = {k: float(v) for k, v in i.find("inertia").attrib.items()}
        local = np.array([[e["ixx"], e["ixy"], e["ixz"]], [e["ixy"], e["iyy"], e["iyz"]],
                          [e["ixz"], e["iyz"], e["izz"]]])
        if m == 0.0 and not local.any():
            return None
        return m, t[:3, 3], t[:3, :3] @ local @ t[:3, :3].T


def link_inertias(text, rows, tip):
    """Per DH link: (mass, CoM in DH frame i, inertia about the CoM in DH frame i axes), and the
    worst placement deviation URDF vs DH."""
    urdf = Urdf(text)
    joints = urdf.chain(tip)
    assert len(joints) == len(rows)
    worst = 0.0
    dh_t_link = []
    for jt, row in zip(joints, rows):
        worst = max(worst, np.abs(jt["placement"] - mdh(*row)).max())
    # Placements agree, so at q = 0 (and hence at every q) DH frame i and URDF link frame i
    # coincide up to round-off; verify along the chain and keep the exact signed permutation.
    t_dh, t_urdf = np.eye(4), np.eye(4)
    for jt, row in zip(joints, rows):
        t_dh, t_urdf = t_dh @ mdh(*row), t_urdf @ jt["placement"]
        rel = np.linalg.inv(t_dh) @ t_urdf
        exact = np.round(rel)
        assert np.abs(rel - exact).max() < 1e-12
        assert np.abs(exact[:3, 3]).max() == 0.0
        dh_t_link.append(exact)
    out = []
    for jt, x in zip(joints, dh_t_link):
        parts = []
        for link, t_link in jt["links"]:
            inertial = urdf.inertial(link)
            if inertial is None:
                continue
            m, c, ic = inertial
            t = x @ t_link
            r = t[:3, :3]
            parts.append((m, r @ c + t[:3, 3], r @ ic @ r.T))
        assert parts, jt["name"]
        if len(parts) == 1:  # as given, without a round trip through m * c / m
            mass, com, inertia = parts[0]
        else:
            mass = sum(p[0] for p in parts)
            com = sum(p[0] * p[1] for p in parts) / mass
            inertia = sum(p[2] + p[0] * ((p[1] - com) @ (p[1] - com) * np.eye(3)
                                         - np.outer(p[1] - com, p[1] - com)) for p in parts)
        assert np.linalg.eigvalsh(inertia).min() > 0
        out.append((jt["name"], [l for l, _ in jt["links"]], mass, com, inertia))
    return out, worst


def rust(name, doc, links):
    def f(v):
        v = float(v) + 0.0  # no negative zero
        s = repr(v)
        return s if ("e" in s or "." in s) else s + ".0"

    lines = [f"/// {line}".rstrip() for line in doc]
    lines.append("#[rustfmt::skip]")
    lines.append(f"const {name}: [LinkInertial; {len(links)}] = [")
    for joint, urdf_links, m, c, i in links:
        lines.append(f"    // {joint}: {', '.join(urdf_links)}")
        lines.append("    LinkInertial {")
        lines.append(f"        mass: {f(m)},")
        lines.append(f"        com: [{', '.join(f(x) for x in c)}],")
        lines.append("        inertia: [")
        for r in i:
            lines.append(f"            [{', '.join(f(x) for x in r)}],")
        lines.append("        ],")
        lines.append("    },")
    lines.append("];")
    return "\n".join(lines)


def main():
    with open(RM65_URDF) as fh:
        rm65_text = fh.read()
    with open(PANDA_URDF) as fh:
        panda_text = fh.read()
    rm65, rm65_dev = link_inertias(snap(rm65_text), RM65_MDH, "Link6")
    panda, panda_dev = link_inertias(panda_text, PANDA_MDH, "panda_link8")
    assert rm65_dev < 1e-15 and panda_dev < 1e-15, (rm65_dev, panda_dev)
    # The unsnapped RM65: placement deviation from exact DH (pi/2 - 1.5708 = 3.67e-6 rad).
    raw_dev = max(np.abs(j["placement"] - mdh(*r)).max()
                  for j, r in zip(Urdf(rm65_text).chain("Link6"), RM65_MDH))
    # Panda flange: DH frame 7 * TransZ(0.107) is the URDF's panda_link8.
    p8 = Urdf(panda_text).parent_joint["panda_link8"]
    assert np.abs(origin(p8) - homogeneous(np.eye(3), [0, 0, PANDA_FLANGE])).max() == 0.0
    print(f"// placement deviation URDF vs DH: rm65 snapped {rm65_dev:.1e}, unsnapped {raw_dev:.2e}, "
          f"panda {panda_dev:.1e}", file=sys.stderr)
    src = "\n\n".join([
        rust("RM65_LINKS", [
            "RM65-B link inertials: RealMan's `rm_65.urdf` (ros2_rm_robot `rm_description`, Apache-2.0),",
            "Link1..Link6, in modified-DH link frames 1..6 (the URDF link frames once its 1.5708 are read",
            "as π/2). Generated by `tools/refgen/preset_inertias.py`.",
        ], rm65),
        rust("PANDA_LINKS", [
            "Panda link inertials: example-robot-data's `panda.urdf` (franka_ros, Apache-2.0),",
            "panda_link1..panda_link7 (panda_link8 is massless; the hand beyond the flange is not",
            "included), in modified-DH link frames 1..7 (the URDF link frames). Generated by",
            "`tools/refgen/preset_inertias.py`.",
        ], panda),
    ])
    if "--check" in sys.argv:
        with open(PRESETS_RS) as fh:
            assert src in fh.read(), "presets.rs differs from the generated constants"
        print("presets.rs holds the generated constants", file=sys.stderr)
    else:
        print(src)


if __name__ == "__main__":
    main()
