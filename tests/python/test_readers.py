"""The files a run leaves, opened by the field's readers: run.h5 by h5py and MDAnalysis (the
README's recipe, run as written), the .vtp frames and frames.pvd by VTK's own XML reader (what
ParaView uses). A reader module that is missing skips its tests with a message."""
import pathlib
import re
import xml.etree.ElementTree as ElementTree

import pytest

from conftest import run, tiny_scene

h5py = pytest.importorskip("h5py", reason="python3-h5py is missing (scripts/setup.sh installs it)")
np = pytest.importorskip("numpy", reason="python3-numpy is missing (scripts/setup.sh installs it)")

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"
RADIUS, Q = 0.5, 0.4  # the tiny scene's spheres: a = sigma / 2, I = q m a^2
LAMBDA, PHASE = 0.5, 0.1


def box_motion(t):
    """X(t) = lambda tri(t + phase) and its velocity."""
    s = (np.asarray(t) + PHASE) % 1.0
    x = np.where(s < 0.25, 4 * s, np.where(s < 0.75, 2 - 4 * s, 4 * s - 4))
    v = np.where((s < 0.25) | (s >= 0.75), 4.0, -4.0)
    return LAMBDA * x, LAMBDA * v


def universe(run_h5):
    """The README's MDAnalysis recipe, run as written but for the file's name."""
    pytest.importorskip("MDAnalysis", reason="python3-mdanalysis is missing (scripts/setup.sh installs it)")
    text = README.read_text()
    marker = text.index("tests/python/test_readers.py runs this block")
    start = text.index("```python\n", marker) + len("```python\n")
    code = text[start:text.index("```", start)]
    assert 'run = "out/demo/run.h5"' in code
    names = {}
    exec(code.replace('run = "out/demo/run.h5"', f"run = {str(run_h5)!r}"), names)
    return names["u"]


def elements(f):
    """Every time-dependent element of the file (a group holding step, time and value)."""
    found = []
    f.visit(lambda name: found.append(name) if isinstance(f[name], h5py.Group) and "value" in f[name] else None)
    return found


def test_mdanalysis_reads_every_frame_with_the_positions_h5py_reads(smooth_run):
    u = universe(smooth_run / "run.h5")
    with h5py.File(smooth_run / "run.h5", "r") as f:
        position = f["particles/all/position/value"][:]
        velocity = f["particles/all/velocity/value"][:]
        time = f["particles/all/position/time"][:]
        step = f["particles/all/position/step"][:]
        L = f["parameters"].attrs["L"]
    assert u.trajectory.n_frames == len(time) == 9  # t = 0, 0.25, ..., 2, each instant once
    assert u.trajectory.units == {"time": "cycle", "length": "sigma", "velocity": "sigma/cycle", "force": None}
    for ts in u.trajectory:
        k = ts.frame
        # MDAnalysis holds coordinates as float32: equal to its rounding (relative 6e-8).
        np.testing.assert_allclose(ts.positions, position[k], rtol=1e-7, atol=0)
        np.testing.assert_allclose(ts.velocities, velocity[k], rtol=1e-7, atol=0)
        assert ts.time == time[k]
        assert ts.data["step"] == step[k]
        np.testing.assert_allclose(ts.dimensions, [L, L, L, 90, 90, 90], rtol=1e-7)  # the box at every frame
    # Each sphere's mass and diameter, time-independent, as the README adds them to the universe.
    with h5py.File(smooth_run / "run.h5", "r") as f:
        assert f["particles/all/mass"].attrs["unit"] == "mass" and f["particles/all/diameter"].attrs["unit"] == "sigma"
        u.add_TopologyAttr("masses", f["particles/all/mass"][:])
        u.add_TopologyAttr("radii", f["particles/all/diameter"][:] / 2)
    assert u.atoms.total_mass() == len(u.atoms) and set(u.atoms.radii) == {0.5}  # one species: sigma = m = 1


def test_mdanalysis_reads_a_rough_run_and_h5py_its_angular_velocities(rough_run):
    u = universe(rough_run / "run.h5")
    with h5py.File(rough_run / "run.h5", "r") as f:
        assert u.trajectory.n_frames == len(f["particles/all/position/time"])
        spin = f["particles/all/angular_velocity"]
        assert spin["value"].shape == (u.trajectory.n_frames, 60, 3)
        assert spin["value"].attrs["unit"] == "rad cycle-1"
        np.testing.assert_array_equal(spin["step"][:], f["particles/all/position/step"][:])
        # The rotational energy observable at each frame's step is (1/2) q a^2 <w_i^2> of that frame.
        observed = f["observables/rotational_energy"]
        rows = {s: r for r, s in enumerate(observed["step"][:])}
        matched = 0
        for k, s in enumerate(spin["step"][:]):
            if s in rows:
                w = spin["value"][k]
                np.testing.assert_allclose(observed["value"][rows[s]], 0.5 * Q * RADIUS**2 * (w**2).mean(axis=0), rtol=1e-12)
                matched += 1
        assert matched == 5  # t = 0, 0.5, 1, 1.5, 2 are samples too
        assert np.abs(spin["value"][:]).max() > 0  # rough spheres spin


def test_units_on_every_element(smooth_run):
    expected = {"position": "sigma", "velocity": "sigma cycle-1", "edges": "sigma", "displacement": "sigma",
                "kinetic_energy_lab": "mass sigma+2 cycle-2", "kinetic_energy_box": "mass sigma+2 cycle-2",
                "kinetic_energy_com": "mass sigma+2 cycle-2", "box_x": "sigma"}
    with h5py.File(smooth_run / "run.h5", "r") as f:
        units = f["h5md/modules/units"]
        assert list(units.attrs["version"]) == [1, 0]
        assert units.attrs["system"] == "reduced"
        found = elements(f)
        assert {name.split("/")[-1] for name in found if name.startswith(("particles", "observables"))} >= set(expected)
        for name in found:
            if not name.startswith(("particles", "observables")):
                continue
            element = name.split("/")[-1]
            if name == "particles/all/box/velocity":
                element = "velocity"
            assert f[name]["value"].attrs["unit"] == expected[element], name
            assert f[name]["time"].attrs["unit"] == "cycle", name


def test_h5md_layout(smooth_run):
    with h5py.File(smooth_run / "run.h5", "r") as f:
        assert list(f["h5md"].attrs["version"]) == [1, 1]
        assert f["h5md/author"].attrs["name"] and f["h5md/creator"].attrs["name"] == b"shaker"
        box = f["particles/all/box"]
        assert box.attrs["dimension"] == 3
        boundary = box.attrs["boundary"]
        assert boundary.dtype.kind == "S"  # H5MD: fixed-length strings
        assert list(boundary) == [b"none"] * 3  # walls everywhere
        # H5MD asks the box's step and time to be position's, by hard link.
        for element in ("velocity", "box/edges", "box/displacement", "box/velocity"):
            assert f[f"particles/all/{element}/time"].id == f["particles/all/position/time"].id, element
            assert f[f"particles/all/{element}/step"].id == f["particles/all/position/step"].id, element


def test_time_and_step_consistent_across_elements(smooth_run):
    with h5py.File(smooth_run / "run.h5", "r") as f:
        per_cycle = int(f["parameters"].attrs["steps_per_cycle"])
        assert per_cycle == 20  # frames every 0.25 cycle between samples every 0.1
        for name in elements(f):
            time, step = f[name]["time"][:], f[name]["step"][:]
            assert step.dtype.kind == "i", name
            assert np.all(np.diff(time) > 0), name  # increasing: each instant stored once
            np.testing.assert_array_equal(step, np.rint(time * per_cycle).astype(step.dtype), err_msg=name)
            assert np.all(np.abs(step - time * per_cycle) < 1e-6), name  # on the grid, not rounded to it
        # A frame and a sample with the same step are the same instant: the sampled energy is the
        # frame's.
        frames, samples = f["particles/all/position"], f["observables/kinetic_energy_lab"]
        rows = {s: r for r, s in enumerate(samples["step"][:])}
        matched = 0
        for k, s in enumerate(frames["step"][:]):
            if s in rows:
                assert samples["time"][rows[s]] == frames["time"][k]
                v = f["particles/all/velocity/value"][k]
                np.testing.assert_allclose(samples["value"][rows[s]], 0.5 * (v**2).mean(axis=0), rtol=1e-12)
                matched += 1
        assert matched == 5  # t = 0, 0.5, 1, 1.5, 2 are samples too (0.25, 0.75, ... are not)


def test_frames_of_reference(smooth_run):
    with h5py.File(smooth_run / "run.h5", "r") as f:
        L = f["parameters"].attrs["L"]
        time = f["particles/all/position/time"][:]
        position = f["particles/all/position/value"]
        assert position.attrs["frame"] == "box"
        assert f["particles/all/velocity/value"].attrs["frame"] == "lab"
        # Box frame: every centre inside the H5MD box, a radius from its walls.
        assert position[:].min() >= RADIUS - 1e-9 and position[:].max() <= L - RADIUS + 1e-9
        # The box's motion at every frame, as the law of motion gives it.
        x, v = box_motion(time)
        np.testing.assert_allclose(f["particles/all/box/displacement/value"][:, 0], x, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(f["particles/all/box/velocity/value"][:, 0], v)
        np.testing.assert_array_equal(f["particles/all/box/displacement/value"][:, 1:], 0)
        assert np.ptp(x) > 0.5  # the frames catch the box in different places
        edges = f["particles/all/box/edges/value"][:]
        np.testing.assert_array_equal(edges, np.broadcast_to(np.diag([L, L, L]), edges.shape))


def test_mdanalysis_reads_a_state_saved_by_the_shell(shaker, work):
    state = work / "state.h5"
    run(shaker, "shell", "-c", f"load {tiny_scene(work)}; run 0.5 cycles; save {state}")
    u = universe(state)
    assert u.trajectory.n_frames == 1
    with h5py.File(state, "r") as f:
        assert u.trajectory[0].time == f["particles/all/position/time"][0] == 0.5
        assert list(f["particles/all/box/displacement/value"][0][1:]) == [0, 0]
        assert f["particles/all/position/value"].attrs["frame"] == "box"


def pvd_entries(pvd):
    """(timestep, part, path) of each DataSet of a .pvd collection."""
    root = ElementTree.parse(pvd).getroot()
    assert root.get("type") == "Collection"
    return [(float(d.get("timestep")), int(d.get("part")), pvd.parent / d.get("file")) for d in root.iter("DataSet")]


def read_vtp(path):
    vtk = pytest.importorskip("vtk", reason="python3-vtk9 is missing (scripts/setup.sh installs it)")
    from vtk.util.numpy_support import vtk_to_numpy
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    data = reader.GetOutput()
    assert data.GetNumberOfPoints() > 0, path
    arrays = {data.GetPointData().GetArrayName(i): vtk_to_numpy(data.GetPointData().GetArray(i))
              for i in range(data.GetPointData().GetNumberOfArrays())}
    return data, vtk_to_numpy(data.GetPoints().GetData()), arrays


@pytest.mark.parametrize("which", ["smooth", "rough"])
def test_vtp_frames_of_a_stored_run_open_with_their_arrays_and_box(shaker, work, smooth_run, rough_run, which):
    source = smooth_run if which == "smooth" else rough_run
    frames = work / f"vtp-{which}"
    run(shaker, "render", source, "--vtp", "--width", 160, "--height", 90, "--frames-dir", frames)
    entries = pvd_entries(frames / "frames.pvd")
    with h5py.File(source / "run.h5", "r") as f:
        time = f["particles/all/position/time"][:]
        position = f["particles/all/position/value"][:]
        velocity = f["particles/all/velocity/value"][:]
        displacement = f["particles/all/box/displacement/value"][:, 0]
        L = f["parameters"].attrs["L"]
        n = position.shape[1]
    assert [t for t, part, _ in entries if part == 0] == list(time)  # the frames' simulation times, exactly
    assert [t for t, part, _ in entries if part == 1] == list(time)
    wanted = {"velocity", "kinetic_energy_lab", "kinetic_energy_box", "radius"}
    if which == "rough":
        wanted |= {"angular_velocity", "rotational_energy"}
    for (t, part, path) in entries:
        k = int(np.flatnonzero(time == t)[0])
        data, points, arrays = read_vtp(path)
        if part == 0:
            assert data.GetNumberOfPoints() == n and data.GetNumberOfVerts() == n
            assert set(arrays) == wanted
            np.testing.assert_array_equal(arrays["radius"], RADIUS)
            # Lab frame: the stored box-frame position plus the box's displacement.
            lab = position[k] + np.array([displacement[k], 0, 0])
            np.testing.assert_allclose(points, lab, rtol=1e-6, atol=1e-6)
            np.testing.assert_allclose(arrays["velocity"], velocity[k], rtol=1e-6, atol=1e-6)
            np.testing.assert_allclose(arrays["kinetic_energy_lab"], 0.5 * (velocity[k]**2).sum(axis=1), rtol=1e-5)
        else:
            assert data.GetNumberOfPoints() == 8 and data.GetNumberOfLines() == 12
            np.testing.assert_allclose(points[:, 0].min(), displacement[k], atol=1e-6)  # the walls at X(t), X(t) + L
            np.testing.assert_allclose(points[:, 0].max(), displacement[k] + L, atol=1e-5)


def test_vtp_frames_of_a_live_run_at_the_picture_times(shaker, work):
    pytest.importorskip("vtk", reason="python3-vtk9 is missing (scripts/setup.sh installs it)")
    scene = tiny_scene(work)
    out = work / "live-vtp"
    run(shaker, "run", scene, "--out", out, "--set", "render.frames_every=0.2", "--set", "render.vtp=true",
        "--set", "render.width=160", "--set", "render.height=90", "--set", "render.chart=false")
    entries = pvd_entries(out / "frames" / "frames.pvd")
    times = sorted({t for t, _, _ in entries})
    assert times == [0.2 * k for k in range(11)]  # frames at exactly k * frames_every, 0 to 2 cycles
    for (_, _, path) in entries:
        assert path.exists(), path
        read_vtp(path)
