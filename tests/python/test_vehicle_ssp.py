"""RegenBlendVehicle.fmu and RegenBlendVehicle.ssp: the archive validates against the SSP
1.0 schema FMPy ships and matches the FMUs it holds; the closed loop follows every schedule
at 1 s, 0.1 s and 0.01 s communication steps without oscillating, and its energy agrees with
the open-loop study where the stated reasons say it must (US06: the machine at P1; NYCC:
the 1 Hz study's own discretisation), those reasons tested as claims."""

import pathlib
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.ssp.ssd import read_ssd, read_ssv
from fmpy.validation import validate_fmu
from lxml import etree

from conftest import CLI, ROOT, Instance

sys.path.insert(0, str(ROOT / "python"))
from regenblend_system import RECORD, Master, openloop, read_system, reversals_per_minute, simulate, summary  # noqa: E402
from regenblend_fmu import schedule as read_schedule  # noqa: E402
from regenblend_system.ssp import NS, fmpy_parameter_set, schema  # noqa: E402

FMU_DIR = ROOT / "target" / "fmu"
SSP = FMU_DIR / "RegenBlendVehicle.ssp"
VEHICLE_FMU = FMU_DIR / "RegenBlendVehicle.fmu"
SCHEDULES = ["udds", "ftp", "us06", "nycc", "hwfet"]
# Each component's parameter set (bound in its ssd:Component, the FMU's own variable names).
SSVS = {"RegenBlend": "resources/RegenBlend.ssv", "Vehicle": "resources/Vehicle.ssv"}
STEPS = [1.0, 0.1, 0.01]
MILE_M = 1609.344
# Schedules the machine can drive in full (US06 asks beyond P1).
DELIVERED = ["udds", "ftp", "nycc", "hwfet"]


@pytest.fixture(scope="module")
def ssp():
    assert SSP.is_file(), f"{SSP} is missing: run `cargo build --release` first"
    return str(SSP)


@pytest.fixture(scope="module")
def runs(ssp):
    """Every schedule at every step through the Gauss-Seidel master."""
    return {(s, h): simulate(ssp, f"{s}.ssd", step_size=h, record=RECORD)
            for s in SCHEDULES for h in STEPS}


def schedule_csv(name):
    return read_schedule(CLI, ROOT / "schedules" / f"{name}.csv")


@pytest.fixture(scope="module")
def study():
    """`regenblend study`'s open-loop Wh/mile per schedule, the FMU's default strategy."""
    return {s: r["wh_per_mile"] for s, r in openloop.study(CLI, FMU_DIR / "RegenBlend.fmu").items()}


def demand(schedule, params_file=None):
    return openloop.demand(CLI, schedule, params_file)


def converged(schedule):
    """The open loop on the schedule's trace resampled every 0.01 s."""
    trace = openloop.resampled_demand(CLI, ROOT / "schedules" / f"{schedule}.csv", 0.01)
    return openloop.run_regenblend(FMU_DIR / "RegenBlend.fmu", trace)


# ---------------------------------------------------------------- the archive

def test_archive_holds_the_ssds_the_parameter_sets_and_both_fmus(ssp):
    with zipfile.ZipFile(ssp) as z:
        names = sorted(z.namelist())
        assert names == sorted(["SystemStructure.ssd", *[f"{s}.ssd" for s in SCHEDULES],
                                *SSVS.values(), "resources/RegenBlend.fmu",
                                "resources/RegenBlendVehicle.fmu"])
        assert z.read("resources/RegenBlend.fmu") == (FMU_DIR / "RegenBlend.fmu").read_bytes()
        assert z.read("resources/RegenBlendVehicle.fmu") == VEHICLE_FMU.read_bytes()
        # The default system is the UDDS variant under a name of its own (OMSimulator keys
        # the variants it imports by their names).
        default = z.read("SystemStructure.ssd").replace(
            b'name="RegenBlendVehicle"', b'name="RegenBlendVehicle_UDDS"', 1).replace(
            b'"RegenBlendVehicle_res.mat"', b'"RegenBlendVehicle_UDDS_res.mat"', 1)
        assert default == z.read("udds.ssd")


def test_every_ssd_and_the_parameter_sets_validate_against_the_ssp_1_0_schema(ssp):
    ssd_schema = schema("SystemStructureDescription.xsd")
    ssv_schema = schema("SystemStructureParameterValues.xsd")
    with zipfile.ZipFile(ssp) as z:
        for name in ["SystemStructure.ssd", *[f"{s}.ssd" for s in SCHEDULES]]:
            root = etree.fromstring(z.read(name))
            assert ssd_schema.validate(root), (name, ssd_schema.error_log)
            assert root.get("version") == "1.0"
        for source in SSVS.values():
            ssv = etree.fromstring(z.read(source))
            assert ssv_schema.validate(ssv), (source, ssv_schema.error_log)
            assert ssv.get("name") == "TableI", source
    # The schema catches what it should: an element out of place.
    bad = etree.fromstring(zipfile.ZipFile(ssp).read("udds.ssd"))
    bad.find("ssd:DefaultExperiment", NS).addprevious(etree.Element(f"{{{NS['ssd']}}}Bogus"))
    assert not ssd_schema.validate(bad)
    # FMPy's own reader (validating) takes the default SSD, each component's bindings (its
    # SSV; the Vehicle's inline schedule after it), none at the System level, and each SSV.
    ssd = read_ssd(ssp, validate=True)
    assert {c.name for c in ssd.system.elements} == {"RegenBlend", "Vehicle"}
    assert ssd.system.parameterBindings == []
    for c in ssd.system.elements:
        sources = [b.source for b in c.parameterBindings]
        # Each its SSV, then inline the variant's schedule (Vehicle) and warning_status
        # (RegenBlend).
        assert sources == [SSVS[c.name], None]
    sizes = [len(read_ssv(ssp, resource=s, validate=True).parameters) for s in SSVS.values()]
    assert sizes[0] > 40 and sizes[1] > 15, sizes


def test_connectors_and_parameters_match_the_fmus_inside(ssp):
    system = read_system(ssp)
    with tempfile.TemporaryDirectory() as tmp, zipfile.ZipFile(ssp) as z:
        z.extractall(tmp)
        mds = {name: read_model_description(f"{tmp}/{src}") for name, src in
               system.components.items()}
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    for comp in root.findall("ssd:System/ssd:Elements/ssd:Component", NS):
        variables = {v.name: v for v in mds[comp.get("name")].modelVariables}
        for c in comp.findall("ssd:Connectors/ssd:Connector", NS):
            v = variables[c.get("name")]
            assert v.causality == c.get("kind"), c.get("name")
            real = c.find("ssc:Real", NS)
            if real is not None:
                assert v.unit == real.get("unit"), c.get("name")
    # The five connections close the loop: speed and demands to RegenBlend, torques back.
    assert sorted(system.connections) == sorted([
        ("Vehicle", "coupling.speed", "RegenBlend", "speed"),
        ("Vehicle", "drive_demand", "RegenBlend", "drive_demand"),
        ("Vehicle", "brake_demand", "RegenBlend", "brake_demand"),
        ("RegenBlend", "machine.torque", "Vehicle", "machine.torque"),
        ("RegenBlend", "friction.torque_at_wheels", "Vehicle", "friction.torque_at_wheels")])
    # Every bound parameter is a parameter of its FMU at its start value (Table I).
    for name, p in system.parameters.items():
        comp, var = name.split(".", 1)
        v = {x.name: x for x in mds[comp].modelVariables}[var]
        assert v.causality == "parameter" and v.initial == "exact", name
        if name == "Vehicle.schedule":
            continue
        if name == "RegenBlend.warning_status":
            # ok in every SSD: OMSimulator takes any Warning as a failure (docs/simulators.md).
            assert (p.type, p.value, v.start) == ("Integer", 2, "1"), name
            continue
        if p.type == "Real":
            assert p.value == float(v.start), name
        elif v.type == "Enumeration":
            # As ssv:Integer with the item's value (OMSimulator applies no ssv:Enumeration).
            assert (p.type, p.value) == ("Integer", int(v.start)), name
        else:
            assert str(p.value).lower() == str(v.start).lower(), name
    settable = {f"{c}.{v.name}" for c, md in mds.items() for v in md.modelVariables
                if v.causality == "parameter" and v.initial == "exact"}
    assert set(system.parameters) == settable


def schedule_items(ssp):
    """The vehicle FMU's Schedule items: name -> value."""
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(ssp) as z:
            z.extract("resources/RegenBlendVehicle.fmu", tmp)
        md = read_model_description(f"{tmp}/resources/RegenBlendVehicle.fmu")
    t = next(t for t in md.typeDefinitions if t.name == "Schedule")
    return {i.name: int(i.value) for i in t.items}


def test_each_variant_binds_its_schedule_and_runs_its_length(ssp):
    items = schedule_items(ssp)
    for s in SCHEDULES:
        system = read_system(ssp, f"{s}.ssd")
        assert system.parameters["Vehicle.schedule"].value == items[s]
        assert (system.start_time, system.stop_time) == (0.0, schedule_csv(s)[0][-1])
        assert system.step_size == 0.1
    assert read_system(ssp).parameters["Vehicle.schedule"].value == items["udds"]


# ---------------------------------------------------------------- the vehicle FMU

def test_fmpy_validate_fmu_reports_no_problem_for_the_vehicle():
    assert validate_fmu(str(VEHICLE_FMU)) == []


def test_fmutool_check_reports_no_error_for_the_vehicle():
    fmutool = pathlib.Path(sys.executable).with_name("fmutool")
    assert fmutool.is_file(), "fmu-manipulation-toolbox is not installed (requirements.txt)"
    r = subprocess.run([str(fmutool), "-input", str(VEHICLE_FMU), "-check"],
                       capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0 and "ERROR" not in out and "No semantic error" in out, out


def test_a_saved_fmu_state_replays_the_run_bit_for_bit():
    with tempfile.TemporaryDirectory() as tmp:
        inst = vehicle_instance(tmp)
        md = read_model_description(str(VEHICLE_FMU))
        vr = {v.name: v.valueReference for v in md.modelVariables}
        out = [vr[n] for n in ("speed", "drive_demand", "brake_demand", "driver.speed_error_integral")]
        inst.fmu.setInteger([vr["schedule"]], [4])  # nycc
        inst.initialize()
        fmu = inst.fmu

        def drive(k0, k1):
            rows = []
            for k in range(k0, k1):
                y = fmu.getReal(out)
                fmu.setReal([vr["machine.torque"]], [0.25 * (y[1] - y[2])])
                fmu.doStep(k * 0.5, 0.5)
                rows.append(fmu.getReal(out))
            return rows

        drive(0, 100)
        saved = fmu.getFMUState()
        first = drive(100, 200)
        fmu.setFMUState(saved)
        assert drive(100, 200) == first
        fmu.setFMUState(fmu.deSerializeFMUstate(fmu.serializeFMUstate(saved)))
        assert drive(100, 200) == first
        assert any(r[0] > 0 for r in first)
        fmu.freeFMUState(saved)
        inst.free()


def vehicle_dir(tmp, edit=None):
    d = extract(str(VEHICLE_FMU), tmp)
    if edit:
        p = pathlib.Path(d) / "resources" / "params.toml"
        p.write_text(edit(p.read_text()))
    return d


def vehicle_instance(tmp, edit=None):
    return Instance(read_model_description(str(VEHICLE_FMU)), vehicle_dir(tmp, edit), "vehicle",
                    logging_on=True)


def refusal(edit):
    """The logger messages of an instantiation that must fail."""
    with tempfile.TemporaryDirectory() as tmp:
        inst = Instance.__new__(Instance)  # kept, with its messages, when __init__ raises
        with pytest.raises(Exception):
            Instance.__init__(inst, read_model_description(str(VEHICLE_FMU)),
                              vehicle_dir(tmp, edit), "vehicle", logging_on=True)
        return " ".join(m for (_, _, m) in inst.messages)


def test_an_incomplete_or_invalid_parameter_file_is_refused_by_name():
    text = refusal(lambda t: t.replace("gear_efficiency = 0.95\n", ""))
    assert "missing vehicle.gear_efficiency" in text and "params.toml" in text, text
    text = refusal(lambda t: t.replace("mass_kg = 1653.8", "mass_kg = -1.0"))
    assert "vehicle.mass_kg = -1" in text, text
    text = refusal(lambda t: t.replace('schedule = "udds"', 'schedule = "wltp"'))
    assert "wltp" in text, text


def test_bad_values_are_rejected_naming_the_variable_and_the_instance_stays_usable():
    with tempfile.TemporaryDirectory() as tmp:
        inst = vehicle_instance(tmp)
        md = read_model_description(str(VEHICLE_FMU))
        vr = {v.name: v.valueReference for v in md.modelVariables}
        with pytest.raises(Exception):
            inst.fmu.setInteger([vr["driver.latency_steps"]], [9])
        with pytest.raises(Exception):
            inst.fmu.setReal([vr["friction.torque_at_wheels"]], [-1.0])
        text = " ".join(inst.errors())
        assert "driver.latency_steps = 9" in text and "friction.torque_at_wheels" in text, text
        inst.initialize()
        inst.fmu.doStep(0.0, 1.0)
        assert inst.fmu.getReal([vr["speed"]]) == [0.0]
        inst.free()


# ---------------------------------------------------------------- the closed loop

def test_every_schedule_the_machine_can_drive_is_followed_within_half_a_kmh(runs):
    for s in DELIVERED:
        for h in STEPS:
            r = summary(runs[s, h])
            assert r["rms_error_kmh"] <= 0.5 and r["max_error_kmh"] < 0.01, (s, h, r)
            assert r["unmet_drive_wh"] == 0.0, (s, h)


def test_us06_falls_behind_where_the_machine_is_at_p1_and_follows_once_it_may_exceed_it(ssp, runs):
    for h in STEPS:
        r = summary(runs["us06", h])
        assert r["rms_error_kmh"] > 0.5 and r["unmet_drive_wh"] > 100.0, (h, r)
    x = summary(simulate(ssp, "us06.ssd", step_size=0.1, record=RECORD,
                         parameters={"RegenBlend.motoring_limit": "extrapolate"}))
    assert x["rms_error_kmh"] <= 0.5 and x["max_error_kmh"] < 0.01, x


def test_no_step_size_makes_the_demand_oscillate(runs):
    """Demand reversals per minute (sign changes of drive - brake). A loop ringing at its
    step would reverse up to 60/h times a minute, more as the step shrinks; this one
    reverses where eq (10) along the schedule does (the open-loop demand with forward
    differences, the force of each schedule segment; up to 15 % more where the force is near
    zero while coasting, as the driver takes the segment's mean speed and the open loop the
    sample's), at every step alike."""
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write('[options]\nderivative_scheme = "forward"\n')
    try:
        for s in SCHEDULES:
            t, v, fd, fb = demand(s, f.name)
            reference = reversals_per_minute(fd - fb, t[-1] - t[0])
            coarse = summary(runs[s, 1.0])["reversals_per_min"]
            assert coarse <= 1.15 * reference + 0.2, (s, coarse, reference)
            for h in STEPS:
                closed = summary(runs[s, h])["reversals_per_min"]
                assert closed <= 1.05 * coarse + 0.2, (s, h, closed, coarse)
    finally:
        pathlib.Path(f.name).unlink()


def test_wh_per_mile_at_a_tenth_of_a_second_is_within_1_percent_where_the_study_is_converged(runs, study):
    """UDDS, FTP, HWFET: within 1 % of `regenblend study`. NYCC: the 1 Hz study is itself 7 %
    below its converged value (the same trace at 0.01 s), so the 1 % bound cannot hold; the
    closed loop's own gap to that value is its coupling work residual. US06: see below."""
    for s in DELIVERED:
        closed = summary(runs[s, 0.1])
        limit = converged(s)
        corrected = closed["wh_per_mile"] + closed["residual_wh_per_mile"]
        assert abs(corrected / limit - 1) < 0.003, (s, corrected, limit)
        study_error = study[s] / limit - 1
        if s == "nycc":
            assert study_error < -0.05 and closed["wh_per_mile"] / study[s] - 1 > 0.01
        else:
            assert abs(study_error) < 0.01
            assert abs(closed["wh_per_mile"] / study[s] - 1) < 0.01, (s, closed, study[s])


def test_the_coupling_residual_vanishes_at_every_step(runs):
    """RegenBlend books each torque at the coupling speed, the mean speed over the step the
    torque acts on: the wheel work it does not book is zero to rounding where the machine
    delivers the demand (every schedule but the US06), at every step."""
    for s in SCHEDULES:
        if s == "us06":
            continue
        r = [summary(runs[s, h])["residual_wh_per_mile"] for h in STEPS]
        assert all(abs(x) < 1e-9 for x in r), (s, r)


def test_us06_energy_agrees_with_the_open_loop_once_the_machine_may_exceed_p1(ssp, runs, study):
    extrapolate = {"RegenBlend.motoring_limit": "extrapolate"}
    closed = summary(simulate(ssp, "us06.ssd", step_size=0.1, record=RECORD,
                              parameters=extrapolate))
    open_ = openloop.run_regenblend(FMU_DIR / "RegenBlend.fmu", demand("us06"),
                                    {"motoring_limit": "extrapolate"})
    assert abs(closed["wh_per_mile"] / open_ - 1) < 0.01, (closed, open_)
    # At P1 the car is behind, drives less far and catches up at full power.
    saturated = summary(runs["us06", 0.1])
    assert saturated["wh_per_mile"] > 1.05 * study["us06"]
    assert saturated["distance_m"] < runs["us06", 0.1]["Vehicle.reference_distance"][-1] - 100


def test_leaving_the_range_is_said_by_the_fmu_that_leaves_it(ssp, capfd):
    """RegenBlend warns beyond P1 on the US06 (the vehicle does not: it integrates what it
    gets), nobody on the UDDS, and the vehicle once when run past its schedule's end: with
    RegenBlend's warning_status = warning as fmi2Warning statuses; with the SSP's ok the
    same messages in the log and RegenBlend's statuses OK."""
    warning = {"RegenBlend.warning_status": "warning"}
    for ssd, stop, expected in [("us06.ssd", None, "RegenBlend"), ("udds.ssd", None, None),
                                ("nycc.ssd", 620.0, "Vehicle")]:
        with Master(ssp, ssd, parameters=warning) as m:
            m.run(step_size=1.0, stop_time=stop, record=RECORD)
            warned = {name for name, n in m.warnings.items() if n > 0}
        assert warned == ({expected} if expected else set()), (ssd, m.warnings)
    said = capfd.readouterr().err.count("beyond the machine's limit P1")
    assert said > 0
    with Master(ssp, "us06.ssd") as m:
        m.run(step_size=1.0, stop_time=None, record=RECORD)
        assert m.warnings["RegenBlend"] == 0, m.warnings
    assert capfd.readouterr().err.count("beyond the machine's limit P1") == said


def test_fmpy_simulate_ssp_runs_the_default_system_and_latency_steps_compensates_its_jacobi_master(ssp):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter

    result = {}
    for latency in (0, 1):
        # Every parameter, enumerations included (ssv:Integer, which FMPy sets with
        # fmi2SetInteger): simulate_ssp applies no binding of the SSD, so the components'
        # sets are passed, named "Component.variable". FMPy 0.3.32 sets a Boolean to
        # `value != 0.0` of its text (fmpy/ssp/simulation.py, set_value), true for any
        # text: right for the one Boolean, Vehicle.driver.anti_windup = true.
        params = fmpy_parameter_set(ssp)
        assert len(params.parameters) == len(read_system(ssp).parameters)
        assert {p.type for p in params.parameters} == {"Real", "Integer", "Boolean"}
        assert [(p.name, p.value) for p in params.parameters if p.type == "Boolean"] == [
            ("Vehicle.driver.anti_windup", "true"), ("Vehicle.driver.detect_latency", "true")]
        params.parameters.append(Parameter(name="Vehicle.driver.latency_steps",
                                           type="Integer", value=str(latency)))
        # FMPy sets every Boolean true (above): detect_latency stays on, so the latency
        # parameter is only where the detection starts.
        r = simulate_ssp(ssp, stop_time=300.0, step_size=0.1, parameter_set=params)
        result[latency] = float(np.sqrt(np.mean((r["Vehicle.speed_error"] * 3.6) ** 2)))
    # Detected from the torques, the Jacobi master's step of latency is compensated from
    # the first launch on whatever latency_steps says (0: that launch goes out a step
    # early once).
    assert result[1] < 0.01 and result[0] < 0.05, result


def test_the_master_refuses_an_algebraic_loop(ssp):
    with Master(ssp) as m:
        vehicle = m.components["Vehicle"]
        vehicle.feedthrough = lambda output: {"machine.torque"}
        with pytest.raises(ValueError, match="algebraic loop"):
            m._order()


def test_the_master_survives_a_logger_fmpy_left_pointing_at_freed_memory():
    """`simulate_fmu(logger=...)` leaves FMPy's process-wide logger proxy pointing at its
    callback, freed when the call returns; the master points the proxy at a logger of its
    own before instantiating, so its FMUs' warnings (RegenBlend beyond P1 on the US06) reach
    a live logger. In a subprocess: the failure is a crash."""
    code = "\n".join([
        "import gc, sys",
        f"sys.path.insert(0, {str(ROOT / 'python')!r})",
        "from fmpy import simulate_fmu",
        "from regenblend_system import RECORD, Master",
        f"simulate_fmu({str(FMU_DIR / 'RegenBlend.fmu')!r}, stop_time=1.0,",
        "             logger=lambda *a: None)",
        "gc.collect()",
        f"with Master({str(SSP)!r}, 'us06.ssd') as m:",
        "    run = m.run(0.1, None, RECORD)",
        "    print(len(run), m.warnings['RegenBlend'])",
    ])
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, (r.returncode, r.stderr[-3000:])
    steps, warnings = r.stdout.split()[-2:]
    # The SSP's warning_status = ok: OK statuses, the warnings in the live logger's output.
    assert int(steps) > 5000 and int(warnings) == 0, r.stdout
    assert r.stderr.count("beyond the machine's limit P1") > 10, r.stderr[-3000:]
