"""Wrong shapes, dtypes, NaN, non-contiguous and Fortran-ordered arrays: clear exceptions or
correct results, never a crash.

Policy: float64 arrays of any memory order are read as they are; integer and float32 arrays
(and lists of numbers) are converted to float64; booleans, complex numbers, strings and
objects raise TypeError."""

import numpy as np
import pytest

import armkit


@pytest.fixture()
def model_data(ur5e):
    return ur5e, ur5e.create_data()


def test_error_hierarchy():
    assert issubclass(armkit.InputError, armkit.Error)
    assert issubclass(armkit.InputError, ValueError)
    for cls in (armkit.ModelError, armkit.PlanningError, armkit.TrajectoryError, armkit.CalibrationError):
        assert issubclass(cls, armkit.Error) and not issubclass(cls, ValueError)


@pytest.mark.parametrize("shape", [(5,), (7,), (6, 1), (2, 3, 6), ()])
def test_wrong_shapes(model_data, shape):
    m, d = model_data
    with pytest.raises(armkit.InputError, match="shape"):
        armkit.rnea(m, d, np.zeros(shape), np.zeros(6), np.zeros(6))


def test_mixed_batch_and_single(model_data):
    m, d = model_data
    with pytest.raises(armkit.InputError, match="batches of the same length"):
        armkit.rnea(m, d, np.zeros((3, 6)), np.zeros(6), np.zeros((3, 6)))
    with pytest.raises(armkit.InputError):
        armkit.rnea(m, d, np.zeros((3, 6)), np.zeros((4, 6)), np.zeros((3, 6)))


@pytest.mark.parametrize("fn", ["rnea", "aba"])
def test_nan_and_inf(model_data, fn):
    m, d = model_data
    q = np.zeros(6)
    bad = q.copy()
    bad[2] = np.nan
    with pytest.raises(armkit.InputError, match="non-finite"):
        getattr(armkit, fn)(m, d, q, bad, q)
    bad[2] = np.inf
    with pytest.raises(armkit.InputError, match="non-finite"):
        getattr(armkit, fn)(m, d, bad, q, q)


def test_integer_lists_and_float32_are_converted(model_data):
    m, d = model_data
    q = np.array([0.0, -1.0, 1.0, 0.0, 1.0, 0.0])
    expected = armkit.gravity(m, d, q)
    np.testing.assert_array_equal(armkit.gravity(m, d, np.array([0, -1, 1, 0, 1, 0])), expected)
    np.testing.assert_array_equal(armkit.gravity(m, d, [0, -1, 1, 0, 1, 0]), expected)
    np.testing.assert_array_equal(armkit.gravity(m, d, q.astype(np.float32)), expected)


@pytest.mark.parametrize("bad", [np.zeros(6, dtype=complex), np.array(["a"] * 6), np.zeros(6, dtype=bool), [None] * 6])
def test_wrong_dtypes_raise_type_error(model_data, bad):
    m, d = model_data
    with pytest.raises(TypeError):
        armkit.gravity(m, d, bad)


def test_non_contiguous_and_fortran(model_data):
    m, d = model_data
    rng = np.random.default_rng(0)
    qs = rng.uniform(-3, 3, size=(20, 6))
    expected = armkit.crba(m, d, qs)
    fortran = np.asfortranarray(qs)
    assert not fortran.flags.c_contiguous
    np.testing.assert_array_equal(armkit.crba(m, d, fortran), expected)
    wide = np.zeros((20, 12))
    wide[:, ::2] = qs
    strided = wide[:, ::2]
    assert not strided.flags.c_contiguous
    np.testing.assert_array_equal(armkit.crba(m, d, strided), expected)
    np.testing.assert_array_equal(armkit.crba(m, d, qs[::-1]), expected[::-1])
    np.testing.assert_array_equal(armkit.crba(m, d, wide[3, ::2]), expected[3])
    readonly = qs.copy()
    readonly.flags.writeable = False
    np.testing.assert_array_equal(armkit.crba(m, d, readonly), expected)


def test_data_of_another_model(ur5e, ur5):
    with pytest.raises(armkit.InputError, match="another model"):
        armkit.gravity(ur5e, ur5.create_data(), np.zeros(6))


def test_frames_and_references(model_data):
    m, d = model_data
    with pytest.raises(armkit.InputError, match="unknown frame"):
        armkit.frame_placement(m, d, "nope")
    with pytest.raises(armkit.InputError, match="out of range"):
        armkit.frame_placement(m, d, 1000)
    with pytest.raises(armkit.InputError, match="reference"):
        armkit.frame_jacobian(m, d, np.zeros(6), "tool", reference="nope")
    with pytest.raises(armkit.InputError, match="threads"):
        armkit.gravity(m, d, np.zeros((2, 6)), threads=0)


def test_model_loading_errors(tmp_path):
    with pytest.raises(armkit.ModelError):
        armkit.Model.from_urdf(tmp_path / "missing.urdf")
    with pytest.raises(armkit.InputError, match="presets"):
        armkit.Model.preset("nope")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/>")
    with pytest.raises(armkit.ModelError):
        armkit.Model.from_urdf(bad)


def test_model_attributes(ur5e):
    assert ur5e.nq == ur5e.nv == 6
    assert "tool" in ur5e.frames and ur5e.tip_frame == "tool"
    assert ur5e.lower_limits.shape == (6,) and ur5e.lower_limits.dtype == np.float64
    assert np.all(ur5e.velocity_limits > 0)
    assert set(armkit.Model.presets()) >= {"ur5e", "panda", "rm65"}


def test_dh_toml(ur5e):
    from conftest import REPO

    rm65 = armkit.Model.from_dh_toml(REPO / "examples/rm65.toml")
    assert rm65.nq == 6
    d = rm65.create_data()
    assert armkit.frame_placement(rm65, d, "flange", q=np.zeros(6)).shape == (4, 4)
