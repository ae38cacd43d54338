"""Two instances are independent; FMU states round-trip exactly, also serialized and
restored in another instance; fmi2Reset returns to the just-instantiated state."""

import random

OUT = ["battery.soc", "energy.battery", "energy.regenerated", "energy.friction",
       "distance", "time", "machine.torque", "battery.current"]


def drive(inst, vr, steps, t0, seed):
    rng = random.Random(seed)
    t = t0
    for _ in range(steps):
        speed = rng.uniform(0.0, 30.0)
        brake, drive_ = (rng.uniform(0, 3000), 0.0) if rng.random() < 0.4 else (0.0, rng.uniform(0, 2500))
        inst.fmu.setReal([vr["speed"], vr["brake_demand"], vr["drive_demand"]], [speed, brake, drive_])
        inst.fmu.doStep(t, 1.0)
        t += 1.0
    return t, inst.fmu.getReal([vr[n] for n in OUT])


def test_two_instances_are_independent(make_instance, vr):
    a, b = make_instance("a"), make_instance("b")
    a.initialize()
    b.initialize()
    b.fmu.setInteger([vr["strategy"]], [1])  # friction only in b
    _, alone = drive(a, vr, 30, 0.0, seed=1)
    c = make_instance("c")
    c.initialize()
    # Interleave c (same as a) with b (different inputs, other strategy).
    rng_b = random.Random(2)
    rng_c = random.Random(1)
    t = 0.0
    for _ in range(30):
        for inst, rng in ((b, rng_b), (c, rng_c)):
            speed = rng.uniform(0.0, 30.0)
            brake, drive_ = (rng.uniform(0, 3000), 0.0) if rng.random() < 0.4 else (0.0, rng.uniform(0, 2500))
            inst.fmu.setReal([vr["speed"], vr["brake_demand"], vr["drive_demand"]], [speed, brake, drive_])
            inst.fmu.doStep(t, 1.0)
        t += 1.0
    assert c.fmu.getReal([vr[n] for n in OUT]) == alone
    assert b.fmu.getReal([vr[n] for n in OUT]) != alone


def test_get_set_fmu_state_round_trips_exactly(make_instance, vr):
    inst = make_instance()
    inst.initialize()
    t, _ = drive(inst, vr, 20, 0.0, seed=3)
    state = inst.fmu.getFMUstate()
    _, first = drive(inst, vr, 25, t, seed=4)
    inst.fmu.setFMUstate(state)
    assert inst.fmu.getReal([vr["time"]]) == [t]
    _, again = drive(inst, vr, 25, t, seed=4)
    assert again == first  # bit-identical
    inst.fmu.freeFMUstate(state)


def test_serialized_state_restores_in_another_instance(make_instance, vr):
    a = make_instance("a")
    a.initialize()
    a.fmu.setInteger([vr["strategy"]], [3])
    t, _ = drive(a, vr, 15, 0.0, seed=5)
    state = a.fmu.getFMUstate()
    blob = a.fmu.serializeFMUstate(state)
    a.fmu.freeFMUstate(state)
    _, from_a = drive(a, vr, 20, t, seed=6)

    b = make_instance("b")  # fresh: parameters, time and strategy come from the state
    restored = b.fmu.deSerializeFMUstate(blob)
    b.fmu.setFMUstate(restored)
    b.fmu.freeFMUstate(restored)
    assert b.fmu.getInteger([vr["strategy"]]) == [3]
    _, from_b = drive(b, vr, 20, t, seed=6)
    assert from_b == from_a


def test_corrupt_serialized_state_is_rejected(make_instance):
    import pytest
    from fmpy.fmi1 import FMICallException

    inst = make_instance()
    inst.initialize()
    state = inst.fmu.getFMUstate()
    blob = bytearray(inst.fmu.serializeFMUstate(state))
    inst.fmu.freeFMUstate(state)
    blob[4] = 99  # format version
    with pytest.raises(FMICallException):
        inst.fmu.deSerializeFMUstate(bytes(blob))
    assert any("version 99" in m for m in inst.errors())


def test_reset_returns_to_just_instantiated(make_instance, vr):
    inst = make_instance()
    inst.fmu.setReal([vr["battery.initial_soc"]], [0.5])
    inst.initialize()
    drive(inst, vr, 10, 0.0, seed=7)
    inst.fmu.reset()
    inst.initialize()
    soc, energy, t = inst.fmu.getReal([vr["battery.soc"], vr["energy.battery"], vr["time"]])
    assert (soc, energy, t) == (0.9, 0.0, 0.0)  # Table I initial SOC, not the 0.5 set before
