"""`python examples/python/dataset.py --problems 50` runs and writes a consistent dataset."""

import subprocess
import sys

import numpy as np

from conftest import REPO


def test_dataset_example(tmp_path):
    out = tmp_path / "ds.npz"
    run = subprocess.run(
        [sys.executable, str(REPO / "examples/python/dataset.py"), "--problems", "50", "-o", str(out)],
        capture_output=True, text=True, timeout=600,
    )
    assert run.returncode == 0, run.stderr
    assert "plans/s" in run.stdout
    d = np.load(out)
    p = len(d["start"])
    assert p >= 25
    assert d["path_offsets"][-1] == len(d["path"]) and len(d["path_offsets"]) == p + 1
    for i in range(p):
        path = d["path"][d["path_offsets"][i]:d["path_offsets"][i + 1]]
        np.testing.assert_array_equal(path[0], d["start"][i])
        np.testing.assert_allclose(path[-1], d["goal"][i])
        traj = d["traj"][d["traj_offsets"][i]:d["traj_offsets"][i + 1]]
        np.testing.assert_allclose(traj[-1], d["goal"][i], atol=1e-9)
