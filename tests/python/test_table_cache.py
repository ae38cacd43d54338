"""The shipped and cached tables through the FMU: an instance whose loss map came from the shipped
resources/loss_map.rblm, or from the process cache (a second instance, an fmi2Reset one, a
parameter set differing only in what the map does not depend on), gives every Real output
at every UDDS step with the same bits as an instance that built its map itself.

Each "fresh" FMU is a copy of the unzipped FMU in its own folder without the shipped map:
the dynamic loader loads a copied library as a library of its own, with a cache of its
own, so its first instance builds the map."""

import shutil
import subprocess

import numpy as np
import pytest

from conftest import CLI, Instance

R_BAT = "battery.internal_resistance"


@pytest.fixture(scope="module")
def udds(tmp_path_factory):
    path = tmp_path_factory.mktemp("udds") / "udds.csv"
    subprocess.run([str(CLI), "demand", "--schedule", "udds", "--csv", str(path)], check=True,
                   capture_output=True)
    return np.loadtxt(path, delimiter=",", skiprows=1)


@pytest.fixture
def copy_fmu(unzipdir, tmp_path):
    """A copy of the unzipped FMU (own library, own cache); `shipped=False` drops the map."""
    count = iter(range(100))

    def make(shipped):
        d = tmp_path / f"fmu{next(count)}"
        shutil.copytree(unzipdir, d)
        if not shipped:
            (d / "resources" / "loss_map.rblm").unlink()
        return str(d)

    return make


def trace(inst, md, vr, rows, params=None, reset=False):
    """Every Real output after every step of `rows`, as one float64 array."""
    fmu = inst.fmu
    if reset:
        fmu.reset()
    for name, value in (params or {}).items():
        fmu.setReal([vr[name]], [value])
    inst.initialize(rows[0, 0])
    outs = [v.valueReference for v in md.modelVariables
            if v.causality == "output" and v.type == "Real"]
    ins = [vr["speed"], vr["drive_demand"], vr["brake_demand"]]
    got = []
    for (t, v, fd, fb), t_next in zip(rows[:-1], rows[1:, 0]):
        fmu.setReal(ins, [v, fd, fb])
        fmu.doStep(t, t_next - t)
        got.append(fmu.getReal(outs))
    assert not inst.errors()
    return np.array(got)


def same_bits(a, b):
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def test_shipped_and_cached_maps_give_the_bits_of_a_self_built_one(md, vr, udds, copy_fmu):
    fresh = Instance(md, copy_fmu(shipped=False), "fresh")
    shipped_dir = copy_fmu(shipped=True)
    first = Instance(md, shipped_dir, "first")
    second = Instance(md, shipped_dir, "second")
    try:
        # Two libraries (two caches), one shared by `first` and `second`.
        assert fresh.fmu.dll._handle != first.fmu.dll._handle == second.fmu.dll._handle
        reference = trace(fresh, md, vr, udds)
        assert same_bits(trace(first, md, vr, udds), reference), "shipped map"
        assert same_bits(trace(second, md, vr, udds), reference), "cached (second instance)"
        assert same_bits(trace(second, md, vr, udds, reset=True), reference), "after fmi2Reset"
    finally:
        for inst in (fresh, first, second):
            inst.free()


def test_a_parameter_set_served_from_the_cache_equals_a_fresh_build(md, vr, udds, copy_fmu):
    # R_bat = 0.03 ohm is not the shipped key: the first instance builds it, later ones
    # reuse it, including one whose gear ratio and charge capacity differ (no input of the
    # map, but of the results) — against fresh builds in libraries of their own.
    base = {R_BAT: 0.03}
    other = {R_BAT: 0.03, "vehicle.gear_ratio": 9.0, "battery.charge_capacity": 300000.0}
    shared = copy_fmu(shipped=True)
    a, b = Instance(md, shared, "a"), Instance(md, shared, "b")
    f1 = Instance(md, copy_fmu(shipped=False), "fresh-base")
    f2 = Instance(md, copy_fmu(shipped=False), "fresh-other")
    try:
        first = trace(a, md, vr, udds, base)
        assert same_bits(first, trace(f1, md, vr, udds, base))
        assert same_bits(trace(b, md, vr, udds, other), trace(f2, md, vr, udds, other))
        assert same_bits(trace(a, md, vr, udds, base, reset=True), first)
        assert not same_bits(first, trace(b, md, vr, udds, reset=True)), "R_bat had no effect"
    finally:
        for inst in (a, b, f1, f2):
            inst.free()


def test_a_corrupt_shipped_map_is_refused_with_its_name(md, copy_fmu):
    d = copy_fmu(shipped=True)
    path = f"{d}/resources/loss_map.rblm"
    data = bytearray(open(path, "rb").read())
    data[len(data) // 2] ^= 0x40
    open(path, "wb").write(bytes(data))
    inst = Instance.__new__(Instance)  # keeps the messages logged before the failure
    with pytest.raises(Exception):
        Instance.__init__(inst, md, d, "corrupt")
    assert any("loss_map.rblm" in m and "checksum" in m for m in inst.errors()), inst.messages
