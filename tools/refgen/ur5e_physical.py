#!/usr/bin/env python3
"""Write tools/refgen/ur5e_physical.json: UR5e link masses, centres of mass and inertia tensors in the
standard-DH link frames, transcribed from Universal Robots' ROS 2 description
(UniversalRobots/Universal_Robots_ROS2_Description, config/ur5e/physical_parameters.yaml).

Run: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/ur5e_physical.py

Frame derivation (checked below): ur_macro.xacro puts each link's <inertial> at
origin xyz=<link>_cog, rpy=<link>_inertia_rotation in the URDF link frame L_i. The ROS 2 UR URDF
(default_kinematics.yaml) chains L_i = L_{i-1} TransX(a_{i-1}) RotX(alpha_{i-1}) TransZ(d_i) RotZ(q_i),
hence L_i = DH_i (TransX(a_i) RotX(alpha_i))^-1: a point p in DH frame i has coordinates
RotX(alpha_i) p + (a_i, 0, 0) in L_i, and the inertial rpy equals RotX(alpha_i) for every link, i.e.
the yaml tensors are about the CoM with axes PARALLEL TO DH LINK FRAME i. So they are used unchanged.
"""
import json, math, os
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
A = [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0]
ALPHA = [math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0]

# transcribed verbatim from physical_parameters.yaml (inertia_parameters)
NAMES = ["shoulder", "upper_arm", "forearm", "wrist_1", "wrist_2", "wrist_3"]
MASS = [3.761, 8.058, 2.846, 1.37, 1.3, 0.365]
COG_URDF = [(0.0, -0.00193, -0.02561), (-0.2125, 0.0, 0.11336), (-0.2422, 0.0, 0.0265),
            (0.0, -0.01634, -0.0018), (0.0, 0.01634, -0.0018), (0.0, 0.0, -0.001159)]
RPY = [(1.570796326794897, 0, 0), (0, 0, 0), (0, 0, 0), (1.570796326794897, 0, 0),
       (-1.570796326794897, 0, 0), (0, 0, 0)]
TENSOR = [  # ixx, ixy, ixz, iyy, iyz, izz
    (0.00700210, 0.00000073, -0.00001053, 0.00648091, 0.00049994, 0.00657286),
    (0.01505885, -0.00005400, 0.00000563, 0.33388086, -0.00000181, 0.33247207),
    (0.00399632, -0.00001365, 0.00137272, 0.07879254, -0.00000660, 0.07848510),
    (0.00165491, -0.00000282, -0.00000438, 0.00135962, 0.00010157, 0.00126279),
    (0.00135617, -0.00000274, 0.00000444, 0.00127827, -0.00005048, 0.00096614),
    (0.00018694, 0.00000006, -0.00000017, 0.00018908, -0.00000092, 0.00025756),
]
# DESIGN.md CoMs in the DH link frames
COM_DH = [(0, -0.02561, 0.00193), (0.2125, 0, 0.11336), (0.15, 0, 0.0265), (0, -0.0018, 0.01634),
          (0, 0.0018, 0.01634), (0, 0, -0.001159)]


def rotx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx


def main():
    links = []
    for i in range(6):
        # checks of the frame derivation
        c_dh = np.array(COM_DH[i], float)
        c_l = rotx(ALPHA[i]) @ c_dh + np.array([A[i], 0, 0])
        assert np.allclose(c_l, COG_URDF[i], atol=1e-12), (i, c_l, COG_URDF[i])
        assert np.allclose(rpy(*RPY[i]), rotx(ALPHA[i]), atol=1e-12), i
        ixx, ixy, ixz, iyy, iyz, izz = TENSOR[i]
        I = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
        assert np.linalg.eigvalsh(np.array(I)).min() > 0
        links.append({"name": NAMES[i] + "_link", "dh_link": i + 1, "mass": MASS[i], "com": list(COM_DH[i]),
                      "inertia": I,
                      "urdf_inertial": {"xyz": list(COG_URDF[i]), "rpy": list(RPY[i]),
                                        "ixx_ixy_ixz_iyy_iyz_izz": list(TENSOR[i])}})
    doc = {
        "robot": "ur5e",
        "source": "https://github.com/UniversalRobots/Universal_Robots_ROS2_Description/blob/"
                  "3426d67483649aae5515acadce69bfe471f2c935/config/ur5e/physical_parameters.yaml "
                  "(inertia_parameters: *_mass, center_of_mass, rotation, tensor); used by urdf/ur_macro.xacro as "
                  "<inertial><origin xyz=cog rpy=inertia_rotation/><inertia .../></inertial>. The yaml's own comment "
                  "refers to https://www.universal-robots.com/articles/ur/application-installation/"
                  "dh-parameters-for-calculations-of-kinematics-and-dynamics/ for the CoMs.",
        "units": {"mass": "kg", "com": "m", "inertia": "kg m^2"},
        "frames": "com: centre of mass in standard-DH link frame i (the frame T_0i of DESIGN.md's UR5e DH table). "
                  "inertia: 3x3 symmetric inertia tensor ABOUT THE CoM, axes parallel to DH link frame i "
                  "(row-major; off-diagonals are the tensor elements I_xy = -sum m x y as in URDF). "
                  "The yaml gives cog/rpy in the ROS URDF link frame L_i = DH_i (TransX(a_i) RotX(alpha_i))^-1; "
                  "its inertial rpy equals RotX(alpha_i), so the tensor axes are the DH axes (checked by "
                  "tools/refgen/ur5e_physical.py; urdf_inertial keeps the raw yaml numbers).",
        "links": links,
    }
    out = os.path.join(HERE, "ur5e_physical.json")
    with open(out, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    print("wrote", out)


if __name__ == "__main__":
    main()
