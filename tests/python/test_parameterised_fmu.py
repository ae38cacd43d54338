"""`regenblend fmu --params FILE --out NAME.fmu`: a parameterised FMU whose
modelDescription.xml start values and resources/params.toml are one parameter set, so an
importer that applies the XML's start values (most do) sets exactly the packed parameters;
the binary and its GUID are the template's; the parameter set's loss map is shipped. An
archive whose params.toml was edited by hand is refused at instantiation, naming the
parameter."""

import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from ctypes import byref

from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.logging import addLoggerProxy

from conftest import CLI, FMU, ROOT, keep_logger_alive

FMU3 = ROOT / "target" / "fmu" / "RegenBlend-fmi3.fmu"

MY_CAR = """\
# Only what differs from Table I: the rest keeps its defaults.
strategy = "electric_as_requested"

[ev.battery]
initial_soc = 0.5
internal_resistance_ohm = 0.05
"""


@pytest.fixture(scope="module")
def my_car(tmp_path_factory):
    d = tmp_path_factory.mktemp("my-car")
    (d / "my.toml").write_text(MY_CAR)
    out = d / "MyCar.fmu"
    r = subprocess.run([str(CLI), "fmu", "--params", str(d / "my.toml"), "--from", str(FMU),
                        "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "battery.initial_soc = 0.5" in r.stderr and "strategy = 2" in r.stderr, r.stderr
    return out


def starts(md):
    return {v.name: v.start for v in md.modelVariables if v.causality == "parameter"}


def test_the_xml_start_values_are_the_packed_set_and_the_binary_is_the_templates(my_car):
    assert validate_fmu(str(my_car)) == []
    md, template = read_model_description(str(my_car)), read_model_description(str(FMU))
    assert md.guid == template.guid, "the same binary, the same interface"
    s, t = starts(md), starts(template)
    assert float(s["battery.initial_soc"]) == 0.5 and float(t["battery.initial_soc"]) == 0.9
    assert float(s["battery.internal_resistance"]) == 0.05
    assert int(s["strategy"]) == 2
    different = {n for n in s if s[n] != t[n]}
    assert different == {"battery.initial_soc", "battery.internal_resistance", "strategy"}
    with zipfile.ZipFile(my_car) as a, zipfile.ZipFile(FMU) as b:
        binaries = [n for n in b.namelist() if n.startswith("binaries/")]
        for n in binaries:
            assert a.read(n) == b.read(n), n
        params = a.read("resources/params.toml").decode()
        assert "initial_soc = 0.5" in params and "internal_resistance_ohm = 0.05" in params
        # The set's own loss map (R_bat is in its key), not the template's.
        assert a.read("resources/loss_map.rblm") != b.read("resources/loss_map.rblm")


def test_an_importer_applying_the_start_values_runs_the_packed_set(my_car):
    # FMPy sets every start value it is given; here the XML's, as most importers do.
    md = read_model_description(str(my_car))
    xml_starts = {v.name: (int(v.start) if v.type == "Enumeration" else float(v.start))
                  for v in md.modelVariables if v.causality == "parameter"}
    t = np.arange(0.0, 11.0)
    inputs = np.array([(ti, 15.0, 0.0, 800.0) for ti in t],
                      dtype=[("time", float), ("speed", float), ("drive_demand", float),
                             ("brake_demand", float)])
    with_starts = simulate_fmu(str(my_car), stop_time=10.0, output_interval=1.0,
                               input=inputs, start_values=xml_starts,
                               output=["battery.soc", "battery.current"])
    plain = simulate_fmu(str(my_car), stop_time=10.0, output_interval=1.0, input=inputs,
                         output=["battery.soc", "battery.current"])
    default = simulate_fmu(str(FMU), stop_time=10.0, output_interval=1.0, input=inputs,
                           output=["battery.soc", "battery.current"])
    assert with_starts["battery.soc"][0] == plain["battery.soc"][0] == 0.5
    assert np.array_equal(with_starts["battery.current"], plain["battery.current"])
    # Another battery and strategy: another current than the default FMU's.
    assert not np.allclose(plain["battery.current"], default["battery.current"])


def test_an_archive_with_an_edited_parameter_file_is_refused_by_name(my_car, tmp_path):
    d = tmp_path / "unzipped"
    with zipfile.ZipFile(my_car) as z:
        z.extractall(d)
    params = d / "resources" / "params.toml"
    params.write_text(params.read_text().replace("initial_soc = 0.5", "initial_soc = 0.7"))
    # An importer that unzips the whole archive: the XML beside resources/ names the
    # parameter that differs.
    messages = []
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(
        lambda env, name, status, category, text: messages.append(text.decode()))
    keep_logger_alive(callbacks.logger)
    addLoggerProxy(byref(callbacks))
    md = read_model_description(str(my_car))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(d),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="edited")
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(callbacks=callbacks)
    assert any("battery.initial_soc = 0.7 in the file, start 0.5 in the XML" in m
               for m in messages), messages
    # FMPy's simulate_fmu unzips only binaries/ and resources/: the fingerprint in the
    # file's header still tells the edit.
    edited = tmp_path / "Edited.fmu"
    shutil.make_archive(str(edited.with_suffix("")), "zip", d)
    shutil.move(str(edited.with_suffix(".zip")), edited)
    messages = []
    with pytest.raises(Exception):
        simulate_fmu(str(edited), stop_time=1.0, logger=lambda *a: messages.append(a[-1]))
    text = " ".join(m.decode() if isinstance(m, bytes) else str(m) for m in messages)
    assert "was changed after it was packed" in text and "regenblend fmu" in text, text


def test_a_bad_parameter_file_is_a_clear_error(tmp_path):
    (tmp_path / "bad.toml").write_text("[ev.battery]\ninitial_soc = 1.5\n")
    r = subprocess.run([str(CLI), "fmu", "--params", str(tmp_path / "bad.toml"), "--from",
                        str(FMU), "--out", str(tmp_path / "Bad.fmu")], capture_output=True,
                       text=True)
    assert r.returncode != 0 and "initial_soc" in r.stderr and "1.5" in r.stderr, r.stderr
    assert not (tmp_path / "Bad.fmu").exists()


def test_an_fmi3_template_gives_an_fmi3_archive_with_the_same_set(my_car, tmp_path):
    # The template's standard is kept: from RegenBlend-fmi3.fmu an FMI 3.0 archive whose
    # instantiationToken is the binary's, whose start values are the set's, and which runs
    # the set exactly as the FMI 2.0 archive packed from the same file does.
    (tmp_path / "my.toml").write_text(MY_CAR)
    out = tmp_path / "MyCar3.fmu"
    r = subprocess.run([str(CLI), "fmu", "--params", str(tmp_path / "my.toml"), "--from",
                        str(FMU3), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "instantiationToken" in r.stderr, r.stderr
    assert validate_fmu(str(out)) == []
    md, template = read_model_description(str(out)), read_model_description(str(FMU3))
    assert md.fmiVersion == "3.0" and md.guid == template.guid
    assert md.modelExchange is not None and md.coSimulation is not None
    s = starts(md)
    assert float(s["battery.initial_soc"]) == 0.5 and int(s["strategy"]) == 2
    assert starts(md).keys() == starts(read_model_description(str(my_car))).keys()
    with zipfile.ZipFile(out) as a, zipfile.ZipFile(FMU3) as b, zipfile.ZipFile(my_car) as c:
        assert sorted(a.namelist()) == sorted(b.namelist())
        for n in (n for n in b.namelist() if n.startswith("binaries/")):
            assert a.read(n) == b.read(n), n
        # One parameter set, one params.toml and loss map whichever standard.
        for n in ("resources/params.toml", "resources/loss_map.rblm"):
            assert a.read(n) == c.read(n), n
    t = np.arange(0.0, 11.0)
    inputs = np.array([(ti, 15.0, 0.0, 800.0) for ti in t],
                      dtype=[("time", float), ("speed", float), ("drive_demand", float),
                             ("brake_demand", float)])
    names = ["battery.soc", "battery.current"]
    three = simulate_fmu(str(out), stop_time=10.0, output_interval=1.0, input=inputs,
                         output=names)
    two = simulate_fmu(str(my_car), stop_time=10.0, output_interval=1.0, input=inputs,
                       output=names)
    assert three["battery.soc"][0] == 0.5
    for n in names:
        assert np.array_equal(three[n], two[n]), n


def test_a_template_of_another_build_is_refused(tmp_path):
    # A template whose GUID / instantiationToken is not this tool's interface is refused
    # before anything is written.
    bad = tmp_path / "Other.fmu"
    with zipfile.ZipFile(FMU3) as z, zipfile.ZipFile(bad, "w") as o:
        for n in z.namelist():
            data = z.read(n)
            if n == "modelDescription.xml":
                data = data.replace(b'instantiationToken="', b'instantiationToken="x')
            o.writestr(n, data)
    (tmp_path / "my.toml").write_text(MY_CAR)
    r = subprocess.run([str(CLI), "fmu", "--params", str(tmp_path / "my.toml"), "--from",
                        str(bad), "--out", str(tmp_path / "Out.fmu")], capture_output=True,
                       text=True)
    assert r.returncode != 0 and "instantiationToken is not" in r.stderr, r.stderr
    assert not (tmp_path / "Out.fmu").exists()
