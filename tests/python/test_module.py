"""`import shaker`, the Python module over the C++ library: its runs give the command line's
numbers bit for bit, its Simulation the engine's states bit for bit whatever the chunking, its
arrays have the documented shapes, frames and units, its errors are the scene's, Ctrl-C leaves
a resumable run, and the vectorised theory equals its scalar calls. CTest runs this file with
PYTHONPATH at build/python (tests/CMakeLists.txt)."""
import json
import os
import pydoc
import signal
import subprocess
import threading
import time

import pytest

from conftest import run, tiny_scene

np = pytest.importorskip("numpy", reason="python3-numpy is missing (scripts/setup.sh installs it)")
import shaker  # noqa: E402
import shaker.theory as th  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
LAMBDA, PHASE = 0.5, 0.1  # the tiny scene's shaker (conftest.TINY)

# About half a second of CPU: an interrupt as soon as it has begun lands mid-run.
LONG = """
name = "long"
[system]
N = 200
rho = 0.5
eps = 0.9
[schedule]
equilibration = 0
averaging_cycles = 80
samples_per_cycle = 10
[output]
histograms = false
"""


@pytest.fixture(scope="module")
def cli(shaker):  # conftest's fixture `shaker` is the binary; the module is `shaker` here
    return shaker


def interrupt_after(seconds, once_exists=None):
    """SIGINT to this process from another thread, as Ctrl-C would send it: `seconds` after
    the folder `once_exists` appears (a run makes its folder first), or after the call."""
    def interrupt():
        while once_exists is not None and not once_exists.exists():
            time.sleep(0.005)
        time.sleep(seconds)
        os.kill(os.getpid(), signal.SIGINT)
    thread = threading.Thread(target=interrupt)
    thread.start()
    return thread


def state(sim):
    """Everything the engine exposes, to compare two simulations bit for bit."""
    e, i = sim.energies(), sim.energy_integral()
    return {"time": sim.time, "positions": sim.positions, "velocities": sim.velocities, "spins": sim.spins,
            "counts": sim.counts.to_dict(), "lab": e.lab, "box": e.box, "com": e.com, "rot": e.rot,
            "integral": np.concatenate([[i.duration], i.lab, i.box, i.com, i.rot]),
            "virial": sim.accumulators.virial}


def assert_same_state(a, b):
    sa, sb = state(a), state(b)
    for key in sa:
        np.testing.assert_array_equal(sa[key], sb[key], err_msg=key)


# ---- runs ----

def test_run_gives_the_command_lines_numbers_and_files_bit_for_bit(cli, work):
    scene_file = tiny_scene(work)
    run(cli, "run", scene_file, "--out", work / "cli")
    result = shaker.run(shaker.Scene.from_file(scene_file, set={"output.dir": str(work / "python")}))
    assert result.status == "ok" and result.out_dir == work / "python"
    by_cli = json.loads((work / "cli" / "summary.json").read_text())
    by_python = json.loads((work / "python" / "summary.json").read_text())
    assert by_python["means"] == by_cli["means"] and by_python["collisions"] == by_cli["collisions"]
    for name, estimate in by_cli["means"].items():
        assert (result.means[name].mean, result.means[name].error) == (estimate["mean"], estimate["error"])
    assert result.counts.pair == by_cli["collisions"]["pair"]
    for file in ("timeseries.csv", "cycles.csv", "blocking.csv"):
        assert (work / "python" / file).read_bytes() == (work / "cli" / file).read_bytes(), file
    # The per-cycle table and the time series as arrays, as the files hold them.
    assert set(result.cycles) >= {"E", "E_xx", "Gamma", "Z_virial"}
    assert result.cycles["E"].shape == (result.cycles_total,) == (2,)
    np.testing.assert_allclose(result.cycles["E"].mean(), result.means["E"].mean, rtol=1e-15)
    series = result.timeseries()
    assert series["time"].shape == (21,)  # t = 0, 0.1, ..., 2 (samples_per_cycle = 10)
    np.testing.assert_array_equal(series["time"], shaker.read_csv(work / "cli" / "timeseries.csv")["time"])
    mean, error = result.means["Gamma"]
    assert 0 < mean < 1.5 and error > 0


def test_a_run_draws_its_pictures_with_the_plugin_the_package_carries(work):
    plugin = os.path.join(os.path.dirname(shaker.__file__), "lib", "libshaker_render.so")
    if not os.path.exists(plugin):
        pytest.skip("built without the render plugin (SHAKER_RENDER=OFF)")
    assert os.environ["SHAKER_RENDER_MODULE"] == plugin
    out = work / "pictures"
    result = shaker.run(shaker.Scene.from_file(tiny_scene(work), set={
        "output.dir": str(out), "render.frames_every": 1, "render.movie": False, "render.width": 160,
        "render.height": 120}))
    assert result.status == "ok"
    assert len(list((out / "frames").glob("frame_*.png"))) == 3  # t = 0, 1, 2


def test_a_scene_from_its_settings_or_a_dict_is_the_same_scene(work):
    scene = shaker.Scene.from_file(tiny_scene(work))
    again = shaker.Scene.from_dict(scene.settings, source="tiny")
    assert again.settings == scene.settings and again.name == "tiny" and again.out_dir == scene.out_dir
    nested = shaker.Scene.from_dict({"system": {"N": 60, "rho": 0.3}, "shaker.lambda": 0.5, "name": "d"})
    flat = shaker.Scene.from_toml('name = "d"\n[system]\nN = 60\nrho = 0.3\n[shaker]\nlambda = 0.5\n')
    assert nested.settings == flat.settings == {"name": "d", "system.N": 60, "system.rho": 0.3, "shaker.lambda": 0.5}
    assert (nested.n, nested.rho, nested.amplitude) == (60, 0.3, 0.5)
    assert nested.box_side == pytest.approx((60 / 0.3) ** (1 / 3), rel=1e-15)
    # Overrides as --set; numpy numbers count as the numbers they hold.
    assert shaker.Scene.from_toml("", set={"system.rho": np.float64(0.25)}).rho == 0.25
    assert shaker.Scene.from_toml("", set={"system": {"N": np.int64(7)}}).n == 7


def test_a_sweep_file_gives_its_points():
    sweep = shaker.Sweep.from_file(os.path.join(DATA, "tiny_sweep.toml"))
    assert len(sweep) == 2 and [p.label for p in sweep] == ["rho=0.2", "rho=0.4"]
    assert [p.varied for p in sweep] == [{"system.rho": 0.2}, {"system.rho": 0.4}]
    assert [s.rho for s in sweep.scenes] == [0.2, 0.4]
    assert str(sweep[-1].scene.out_dir) == os.path.join("out", "tiny_sweep", "rho=0.4")
    assert len(shaker.Sweep.from_dict({"system.rho": [0.1, 0.2], "system.eps": [0.8, 0.9, 1.0]})) == 6
    assert len(shaker.Sweep.from_toml("[system]\nrho = 0.5\n")) == 1
    # sweep.replicas: every point with that many seeds, the seed one more swept key.
    replicas = shaker.Sweep.from_file(os.path.join(DATA, "tiny_sweep.toml"), set={"sweep.replicas": 2})
    assert [p.label for p in replicas] == ["rho=0.2,seed=1", "rho=0.2,seed=2", "rho=0.4,seed=1", "rho=0.4,seed=2"]
    assert [p.scene.settings["schedule.seed"] for p in replicas] == [1, 2, 1, 2]
    assert replicas[3].varied == {"system.rho": 0.4, "schedule.seed": 2}


def test_keyboard_interrupt_leaves_a_run_that_the_command_line_resumes_bit_for_bit(cli, work):
    scene_file = work / "long.toml"
    scene_file.write_text(LONG)
    out = work / "interrupted"
    timer = interrupt_after(0.05, once_exists=out)
    with pytest.raises(KeyboardInterrupt):
        shaker.run(shaker.Scene.from_file(scene_file, set={"output.dir": str(out)}))
    timer.join()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and (out / "checkpoint.h5").exists()
    assert 0 < summary["cycles"]["total"] < 80
    run(cli, "run", "--resume", out)
    run(cli, "run", scene_file, "--out", work / "straight")
    resumed = json.loads((out / "summary.json").read_text())
    straight = json.loads((work / "straight" / "summary.json").read_text())
    assert resumed["status"] == "ok" and not (out / "checkpoint.h5").exists()
    assert resumed["means"] == straight["means"] and resumed["collisions"] == straight["collisions"]


def test_resume_continues_an_interrupted_run(cli, work):
    scene_file = tiny_scene(work)
    out = work / "stopped"
    stopped = subprocess.run([str(cli), "run", scene_file, "--out", out, "--stop-after", "1"], capture_output=True)
    assert stopped.returncode == 130  # interrupted
    result = shaker.resume(out)
    assert result.status == "ok" and result.cycles_total == 2 and result.out_dir == out
    straight = shaker.run(shaker.Scene.from_file(scene_file, set={"output.dir": str(work / "unstopped")}))
    assert {k: tuple(v) for k, v in result.means.items()} == {k: tuple(v) for k, v in straight.means.items()}
    with pytest.raises(shaker.CheckpointError, match="checkpoint.h5"):
        shaker.resume(out)  # finished: the checkpoint is gone


# ---- the simulation ----

def test_simulation_states_equal_the_engines_in_a_run_bit_for_bit(smooth_run, work):
    h5py = pytest.importorskip("h5py", reason="python3-h5py is missing (scripts/setup.sh installs it)")
    sim = shaker.Simulation(shaker.Scene.from_file(tiny_scene(work)))
    with h5py.File(smooth_run / "run.h5", "r") as f:
        frames = f["particles/all"]
        times = frames["position/time"][:]
        assert len(times) == 9
        for k, t in enumerate(times):
            sim.run_until(t)
            assert sim.time == t
            box_frame = sim.positions - np.array([sim.box_x, 0.0, 0.0])
            np.testing.assert_array_equal(box_frame, frames["position/value"][k])
            np.testing.assert_array_equal(sim.velocities, frames["velocity/value"][k])
            assert sim.box_x == frames["box/displacement/value"][k][0]
            assert sim.box_v == frames["box/velocity/value"][k][0]


def test_energy_integrals_are_the_runs_per_cycle_means_bit_for_bit(work):
    scene = shaker.Scene.from_file(tiny_scene(work), set={"output.dir": str(work / "cycles")})
    result = shaker.run(scene)
    sim = shaker.Simulation(scene)
    for k in range(result.cycles_total):
        sim.run_until(k)
        sim.restart_integrals()
        sim.run(cycles=1)
        i = sim.energy_integral()
        assert i.duration == pytest.approx(1.0, abs=1e-12)
        lab = i.lab * (1.0 / i.duration)  # as the run computes its cycle's means
        assert (lab[0], lab[1], lab[2]) == (result.cycles["E_xx"][k], result.cycles["E_yy"][k], result.cycles["E_zz"][k])
        assert lab.sum() == result.cycles["E_trans"][k]


@pytest.mark.parametrize("rough", [False, True])
def test_chunkings_and_collision_targets_give_the_same_state(work, rough):
    sets = {"system.beta": 0.5, "system.beta_w": 0.5} if rough else {}
    scene = shaker.Scene.from_file(tiny_scene(work), set=sets)
    straight, chunked, by_collisions = (shaker.Simulation(scene) for _ in range(3))
    straight.run(cycles=3)
    chunked.run_until(0.37)
    chunked.run(cycles=1.1)
    chunked.run(cycles=0)
    chunked.run_until(2.0)
    chunked.run_until(3.0)
    target = straight.counts.collisions // 2
    by_collisions.run(collisions=target)
    assert target <= by_collisions.counts.collisions <= target + 3
    by_collisions.run_until(3.0)
    assert straight.time == 3.0
    assert_same_state(straight, chunked)
    assert_same_state(straight, by_collisions)
    if rough:
        assert np.abs(straight.spins).max() > 0


def test_a_collision_target_stops_at_the_same_time_every_time(work):
    scene = shaker.Scene.from_file(tiny_scene(work))
    a, b = shaker.Simulation(scene), shaker.Simulation(scene)
    a.run(collisions=500)
    b.run(collisions=500)
    assert a.time == b.time and a.counts.to_dict() == b.counts.to_dict()
    a.run(collisions=0)
    assert a.time == b.time


def test_keyboard_interrupt_stops_a_simulation_at_a_chunk_and_it_goes_on_unchanged(work):
    scene = shaker.Scene.from_toml(LONG)
    sim = shaker.Simulation(scene)
    timer = interrupt_after(0.2)
    with pytest.raises(KeyboardInterrupt):
        sim.run(cycles=1e6)
    timer.join()
    assert 0 < sim.time < 1e6
    end = np.ceil(sim.time) + 0.5
    sim.run_until(end)
    fresh = shaker.Simulation(scene)
    fresh.run_until(end)
    assert_same_state(sim, fresh)


def test_arrays_have_the_documented_shapes_frames_and_units(work):
    scene = shaker.Scene.from_file(tiny_scene(work))
    sim = shaker.Simulation(scene)
    sim.run(cycles=1.3)
    n, L = 60, sim.box_side
    for name in ("positions", "velocities", "spins"):
        array = getattr(sim, name)
        assert array.shape == (n, 3) and array.dtype == np.float64 and not array.flags.writeable, name
        with pytest.raises(ValueError):
            array[0, 0] = 1.0
    assert not sim.spins.any()  # smooth spheres
    # The saw-tooth: X(t) = lambda tri(t + phase), V = +-4 lambda (sigma per cycle).
    s = (sim.time + PHASE) % 1.0
    X = LAMBDA * (4 * s if s < 0.25 else 2 - 4 * s if s < 0.75 else 4 * s - 4)
    assert sim.box_x == pytest.approx(X, abs=1e-12) and abs(sim.box_v) == 4 * LAMBDA
    # Lab-frame positions: the box-frame x is inside [a, L - a] of the moving box, y and z of the fixed one.
    box_frame = sim.positions - [sim.box_x, 0, 0]
    assert box_frame.min() >= 0.5 - 1e-9 and box_frame.max() <= L - 0.5 + 1e-9
    # Energies per sphere and axis, m = 1; the sums over spheres run in another order here.
    v, e = sim.velocities, sim.energies()
    np.testing.assert_allclose(e.lab, 0.5 * (v ** 2).mean(axis=0), rtol=1e-13)
    np.testing.assert_allclose(e.com, 0.5 * v.var(axis=0), rtol=1e-12)
    np.testing.assert_allclose(e.box[0], 0.5 * ((v[:, 0] - sim.box_v) ** 2).mean(), rtol=1e-13)
    assert e.gamma == pytest.approx(1.5 * (e.lab[1] + e.lab[2]) / e.lab.sum(), rel=1e-15) and sim.gamma == e.gamma
    assert e.total == e.translational == pytest.approx(e.lab.sum(), rel=1e-15) and e.time == sim.time
    np.testing.assert_allclose(sim.momentum, v.sum(axis=0), rtol=1e-12, atol=1e-12)
    assert sim.min_pair_distance() >= 1 - 1e-9
    assert sim.counts.collisions == sim.counts.pair + sim.counts.wall_x_low + sim.counts.wall_x_high + sim.counts.wall_lateral


def test_rough_spheres_spins_carry_the_rotational_energy(work):
    sim = shaker.Simulation(shaker.Scene.from_file(tiny_scene(work), set={"system.beta": 0.5}))
    sim.run(cycles=1)
    w, e = sim.spins, sim.energies()
    assert sim.rough and w.shape == (60, 3) and np.abs(w).max() > 0
    np.testing.assert_allclose(e.rot, 0.5 * 0.4 * 0.25 * (w ** 2).mean(axis=0), rtol=1e-13)  # (1/2) q a^2 <w_i^2>


def test_an_elastic_periodic_gas_keeps_its_energy_and_its_integral_is_exact():
    scene = shaker.Scene.from_dict({"system": {"N": 64, "rho": 0.4, "eps": 1.0, "x_boundary": "periodic",
                                               "lateral": "periodic"}, "shaker.law": "none"})
    sim = shaker.Simulation(scene)
    E = sim.energies().lab.sum()
    sim.run(cycles=0.5)
    sim.restart_integrals()
    sim.run(cycles=2)
    i = sim.energy_integral()
    assert i.duration == pytest.approx(2.0, rel=1e-14)
    assert sim.counts.pair > 100
    # Elastic pairs move energy between axes but keep its sum: the integral is E times the duration.
    assert i.lab.sum() / i.duration == pytest.approx(E, rel=1e-12)
    assert sim.energies().lab.sum() == pytest.approx(E, rel=1e-12)


def test_live_restitution_and_shaker(work):
    sim = shaker.Simulation(shaker.Scene.from_file(tiny_scene(work)))
    sim.run(cycles=0.5)
    sim.set_restitution(eps=1.0)
    sim.set_shaker(amplitude=0)
    assert sim.restitution.eps == 1.0 and sim.restitution.eps_w == 1.0 and sim.amplitude == 0 and sim.law == "sawtooth"
    # Elastic spheres in an unshaken walled box keep their energy: the change took effect.
    X, E = sim.box_x, sim.energies().total
    sim.run(cycles=2)
    assert sim.box_x == X and sim.energies().total == pytest.approx(E, rel=1e-12)
    sim.set_shaker(amplitude=0.2, law="sine")
    assert (sim.law, sim.amplitude) == ("sine", 0.2)
    with pytest.raises(ValueError, match="eps: 1.5 is outside"):
        sim.set_restitution(eps=1.5)
    with pytest.raises(ValueError, match="makes the spheres rough"):
        sim.set_restitution(beta=0.5)
    with pytest.raises(ValueError, match="law: 'square'"):
        sim.set_shaker(law="square")
    periodic = shaker.Simulation(shaker.Scene.from_dict({"system": {"N": 20, "x_boundary": "periodic"}, "shaker.law": "none"}))
    with pytest.raises(ValueError):
        periodic.set_shaker(law="sawtooth")
    with pytest.raises(ValueError):
        sim.run_until(sim.time - 1)
    with pytest.raises(TypeError):
        sim.run(cycles=1, collisions=10)


# ---- errors ----

def test_scene_errors_name_the_file_the_key_and_the_reason():
    with pytest.raises(shaker.SceneError) as bad:
        shaker.Scene.from_file(os.path.join(DATA, "bad_eps.toml"))
    assert bad.value.file.endswith("bad_eps.toml") and bad.value.key == "system.eps"
    assert bad.value.reason == "1.5 is outside [0, 1]" and str(bad.value) == f"{bad.value.file}: system.eps: 1.5 is outside [0, 1]"
    assert isinstance(bad.value, ValueError)
    with pytest.raises(shaker.SceneError) as typo:
        shaker.Scene.from_file(os.path.join(DATA, "typo_table.toml"))
    assert (typo.value.key, typo.value.reason) == ("shakr.lambda", "unknown key (did you mean shaker.lambda?)")
    with pytest.raises(shaker.SceneError) as missing:
        shaker.Scene.from_file("nowhere.toml")
    assert (missing.value.file, missing.value.key, missing.value.reason) == ("nowhere.toml", "", "cannot be opened (does it exist?)")
    with pytest.raises(shaker.SceneError) as override:
        shaker.Scene.from_file(os.path.join(DATA, "tiny_sweep.toml"), set={"system.N": 0})
    assert (override.value.key, override.value.reason) == ("system.N", "0 is outside [1, 100000000]")
    with pytest.raises(shaker.SceneError) as unknown:
        shaker.Scene.from_toml("", set={"system.rhoo": 0.5})
    assert (unknown.value.file, unknown.value.key) == ("--set", "system.rhoo")
    with pytest.raises(shaker.SceneError) as from_dict:
        shaker.Scene.from_dict({"system": {"rho": 2}}, source="mine")
    assert (from_dict.value.file, from_dict.value.key, from_dict.value.reason) == ("mine", "system.rho", "2 is outside (0, 1.4]")
    with pytest.raises(shaker.SceneError, match="is a sweep of 2 points: use shaker.Sweep.from_file") as sweep:
        shaker.Scene.from_file(os.path.join(DATA, "tiny_sweep.toml"))
    assert sweep.value.key == ""
    with pytest.raises(shaker.SceneError) as toml:
        shaker.Scene.from_toml("[system\n")
    assert toml.value.reason.startswith("line 1:")
    # A density the placement cannot reach is found when the spheres are placed.
    with pytest.raises(shaker.SceneError) as dense:
        shaker.Simulation(shaker.Scene.from_dict({"system": {"N": 501, "rho": 1.2}}))
    assert dense.value.key == "system.rho" and "out of reach" in dense.value.reason
    with pytest.raises(shaker.SceneError) as unwritable:
        shaker.run(shaker.Scene.from_dict({"system.N": 10, "output.dir": "/proc/shaker"}))
    assert unwritable.value.key == "output.dir" and unwritable.value.reason.startswith("cannot write to '/proc/shaker'")
    with pytest.raises(TypeError, match="system.rho"):
        shaker.Scene.from_dict({"system.rho": object()})


# ---- theory ----

def test_theory_arrays_equal_the_scalar_calls_and_broadcast():
    rho = np.array([[0.05], [0.3], [0.6], [0.9]])  # (4, 1) against (3,): (4, 3)
    eps = np.array([0.5, 0.9, 1.0])
    s = th.solve_energy(rho, eps, 0.5, 500, model="balance")
    assert s.E_star.shape == s.found.shape == s.message.shape == (4, 3) and s.found.dtype == bool
    for i in range(4):
        for j in range(3):
            one = th.solve_energy(float(rho[i, 0]), float(eps[j]), 0.5, 500, model="balance")
            assert isinstance(one.E_star, float) and isinstance(one.found, bool) and isinstance(one.message, str)
            assert (s.found[i, j], s.message[i, j]) == (one.found, one.message)
            np.testing.assert_array_equal(s.E_star[i, j], one.E_star)
            np.testing.assert_array_equal(s.T_star[i, j], one.T_star)
    # eps = 1 dissipates nothing: no steady state, NaN, and the reason.
    assert not s.found[:, 2].any() and np.isnan(s.E_star[:, 2]).all()
    assert "no steady state" in th.solve_energy(0.5, 1.0, 0.5).message
    paper = th.solve_energy(rho[:, 0], 0.9, [0.01, 0.5, 1.0, 2.0], model="paper")
    assert paper.found.all() and (paper.E_star == paper.T_star).all()
    assert not th.solve_energy(0.5, 0.9, 1.0, 2.5).found  # N must be whole

    grid = np.linspace(0.01, 0.9, 7)
    for f in (th.packing_fraction, th.carnahan_starling_Z, th.contact_value, th.phi_P, th.phi_W, th.pressure_dagger,
              th.ideal_gas_entropy_dagger, th.cs_excess_entropy, th.entropy_dagger):
        values = f(grid)
        assert values.shape == (7,) and [f(float(x)) for x in grid] == list(values), f.__name__
    y = np.pi * grid / 6
    np.testing.assert_allclose(th.carnahan_starling_Z(grid), (1 + y + y * y - y ** 3) / (1 - y) ** 3, rtol=1e-14)
    transport = th.enskog(grid)
    assert [th.enskog(float(x)).eta for x in grid] == list(transport.eta)
    scaling = th.scaling_laws(grid, 2.0)
    assert [th.scaling_laws(float(x), 2.0).p_star for x in grid] == list(scaling.p_star)
    g = th.bmcsl_contact_values(1.0, [1.0, 1.5], 0.5, 0.4)
    assert g.g11.shape == (2,) and g.g11[0] == g.g22[0] == pytest.approx(th.contact_value(0.4), rel=1e-14)
    r = th.hcs_temperature_ratio([1.0, 4.0], 1.0, 0.5, 0.1, 0.9, 0.9, 0.9)
    assert r.found.all() and r.ratio[0] == pytest.approx(1.0, rel=1e-12) and r.ratio[1] == th.hcs_temperature_ratio(4.0, 1.0, 0.5, 0.1, 0.9, 0.9, 0.9).ratio
    m = th.solve_mixture_balance(m_b=[1.0, 8.0], sigma_b=[1.0, 2.0], rho=0.3)
    assert m.found.all() and m.T_a[1] == th.solve_mixture_balance(m_b=8.0, sigma_b=2.0, rho=0.3).T_a
    assert th.balance_small_V_kT([0.3, 0.5], 0.9, 0.1, 500)[1] == th.balance_small_V_kT(0.5, 0.9, 0.1, 500)
    assert np.isnan(th.box_side(0.5, 2.5)) and th.box_side(0.5, 500) == pytest.approx(10.0, rel=1e-15)


# ---- help ----

def test_everything_public_has_a_docstring_and_help_renders():
    for name in shaker.__all__:
        obj = getattr(shaker, name)
        assert obj.__doc__ and obj.__doc__.strip(), name
        for member, value in vars(obj).items() if isinstance(obj, type) else []:
            if not member.startswith("_") and (callable(value) or isinstance(value, property)):
                assert getattr(obj, member).__doc__, f"{name}.{member}"
    for name in dir(th):
        if not name.startswith("_"):
            assert getattr(th, name).__doc__, f"theory.{name}"
    text = pydoc.render_doc(shaker, renderer=pydoc.plaintext)
    assert "Simulation" in text and "run_until" in text and "SceneError" in text
    assert shaker.Simulation.__module__ == "shaker" and th.__name__ == "shaker.theory"
    keys = {k.key: k for k in shaker.scene_keys()}
    assert keys["system.rho"].default == "0.5" and keys["system.eps"].range == "[0, 1]"
