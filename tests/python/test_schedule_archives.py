"""RegenBlendVehicle-<schedule>.ssp, one archive per schedule beside the variant archive:
its SystemStructure.ssd follows that schedule and its vehicle FMU carries the schedule as its
start value, so an engine that sets no Enumeration and applies the components' parameter
sets but not the Vehicle's inline schedule binding beside its SSV (libcosim applies a
component's first set, Ecos the set `init` names: the car's) runs that schedule as shipped,
and one that applies every binding (the project's master, OMSimulator) runs exactly the
variant of RegenBlendVehicle.ssp."""

import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

import engines as E
import importers as I
from conftest import ROOT
from test_omsimulator_ssp import BEYOND_P1, assert_equal_to_master, omsimulator_run

sys.path.insert(0, str(ROOT / "python"))
from regenblend_fmu import wh_per_mile  # noqa: E402
from regenblend_system import RECORD, read_system, simulate  # noqa: E402

FMU_DIR = ROOT / "target" / "fmu"
SCHEDULES = ["udds", "ftp", "us06", "nycc", "hwfet"]
STOP_S = {"udds": 1369.0, "ftp": 1874.0, "us06": 600.0, "nycc": 598.0, "hwfet": 765.0}


def archive(schedule):
    path = FMU_DIR / f"RegenBlendVehicle-{schedule}.ssp"
    assert path.is_file(), f"{path} is missing: run `cargo build --release` first"
    return path


@pytest.mark.parametrize("schedule", SCHEDULES)
def test_each_archive_is_its_schedule_in_the_master_as_the_variant(schedule):
    ssp = archive(schedule)
    with zipfile.ZipFile(ssp) as z:
        assert [n for n in z.namelist() if n.endswith(".ssd")] == ["SystemStructure.ssd"]
        z.extract("resources/RegenBlendVehicle.fmu", ssp.parent / f".{schedule}")
    vehicle = read_model_description(str(ssp.parent / f".{schedule}" / "resources" /
                                         "RegenBlendVehicle.fmu"))
    start = {v.name: v.start for v in vehicle.modelVariables}
    items = [i.name for i in next(t for t in vehicle.typeDefinitions if t.name == "Schedule").items]
    assert items[int(start["schedule"]) - 1] == schedule
    s = read_system(str(ssp))
    assert s.stop_time == STOP_S[schedule] and s.step_size == 0.1
    ours = simulate(str(ssp), record=RECORD)
    variant = simulate(str(FMU_DIR / "RegenBlendVehicle.ssp"), f"{schedule}.ssd", record=RECORD)
    for name in RECORD:
        assert np.array_equal(ours[name], variant[name]), name


def converged_wh_per_mile(schedule):
    """The closed loop's Wh/mile at a tenth of the shipped step: RegenBlendSystem.fmu (the
    same coupling as the master, tests/python/test_system_fmu.py) at internal_step 0.01 s,
    the whole schedule in one DoStep."""
    from fmpy import simulate_fmu
    fmu = ROOT / "target" / "fmu" / "RegenBlendSystem.fmu"
    index = SCHEDULES.index(schedule) + 1  # the FMU's SystemSchedule items, in order
    r = simulate_fmu(str(fmu), stop_time=STOP_S[schedule], output_interval=STOP_S[schedule],
                     start_values={"schedule": index, "internal_step": 0.01},
                     output=["consumption"])
    return float(r["consumption"][-1])


@pytest.mark.parametrize("schedule", SCHEDULES)
def test_libcosim_and_ecos_run_each_schedule_as_shipped(schedule):
    libcosim, ecos = E.import_libcosim, E.import_ecos
    try:
        libcosim()
        ecos()
    except ImportError as e:
        pytest.skip(f"an engine is missing: {e}")
    ssp = archive(schedule)
    rec = ["RegenBlend.energy.battery", "Vehicle.distance"]
    car = read_system(str(ssp)).parameter_set  # the set Ecos applies when `init` names it
    runs = {"libcosim": E.libcosim_ssp(ssp, 0.1, STOP_S[schedule], rec),
            "ecos": E.ecos_ssp(ssp, 0.1, STOP_S[schedule], rec, car)}
    master = simulate(str(ssp), record=RECORD)
    master_wh = wh_per_mile(master["RegenBlend.energy.battery"][-1], master["Vehicle.distance"][-1])
    converged = converged_wh_per_mile(schedule)
    # The same answer under any master: the Gauss-Seidel master and both Jacobi engines at
    # the shipped 0.1 s within 0.2 % of the step-converged figure (the vehicle detects the
    # engines' step of latency and sends the speed predicted over the step each torque
    # acts on; docs/closed-loop.md).
    assert master_wh == pytest.approx(converged, rel=2e-3), (master_wh, converged)
    for engine, end in runs.items():
        wh = wh_per_mile(end[rec[0]], end[rec[1]])
        print(f"{schedule} {engine}: {wh:.3f} Wh/mile, master {master_wh:.3f}, 0.01 s {converged:.3f}")
        assert end[rec[1]] == pytest.approx(master["Vehicle.distance"][-1], rel=2e-3), engine
        assert wh == pytest.approx(converged, rel=2e-3), (engine, wh, converged)
    # The two engines agree (Ecos' time is the sum of its steps, libcosim's whole
    # nanoseconds: 1.8e-6 relative on the NYCC, as measured).
    a, b = (wh_per_mile(runs[e][rec[0]], runs[e][rec[1]]) for e in runs)
    assert a == pytest.approx(b, rel=1e-5)


@pytest.mark.parametrize("schedule", ["udds", "nycc", "us06"])
def test_omsimulator_runs_each_archive_as_the_master(schedule, tmp_path):
    """The US06 beyond P1 too: its SSD binds RegenBlend's warning_status = ok, so
    OMSimulator keeps every value (test_omsimulator_ssp.py)."""
    I.require_importers()
    ssp = archive(schedule)
    status, log, columns = omsimulator_run(ssp, "SystemStructure.ssd", tmp_path)
    accepted = BEYOND_P1 if schedule == "us06" else ()
    assert I.omsimulator_problems(status, log, accepted) == [], log[-3000:]
    # The master's as the variant of RegenBlendVehicle.ssp is (test_omsimulator_ssp.py: 1e-6,
    # the NYCC's stop and go included).
    assert_equal_to_master(columns, ssp, "SystemStructure.ssd", f"{schedule} archive")
