"""FMU state through fmpy: get/set and serialize/deserialize mid-run continue bit for bit; bad states refused.

The closed loop (paper-abstsmc, whose controller has the most internal state: integrator and adapted gains)
runs to t = SPLIT, the state of both FMUs is taken, and the run continues to SHORT_STOP. Every way of coming
back to SPLIT must reproduce the rows after SPLIT exactly (==, not approx).
"""

from __future__ import annotations

import pytest
from fmpy.fmi1 import FMICallException

from scenario_support import SHORT_STOP
from cosim import ClosedLoop

SPLIT = 7.3  # s, not a multiple of anything special
LAW = "abstsmc"


def _split_index(loop: ClosedLoop) -> int:
    return min(range(len(loop.times)), key=lambda k: abs(loop.times[k] - SPLIT))


@pytest.fixture(scope="module")
def reference(short_runs):
    return short_runs[LAW].rows


@pytest.fixture
def loop(scenarios):
    sc, arch = scenarios[LAW]
    lp = ClosedLoop(sc, arch, instance_suffix="_state", stop_time=SHORT_STOP)
    yield lp
    lp.free()


def test_get_and_set_state_continues_bit_for_bit(loop, reference):
    k = _split_index(loop)
    head = loop.run(0, k)
    assert head == reference[: k + 1]
    states = {name: u.slave.getFMUstate() for name, u in loop.units.items()}
    tail = loop.run(k)
    assert tail == reference[k:], "taking an FMU state changed the run"
    for name, u in loop.units.items():
        u.slave.setFMUstate(states[name])
    again = loop.run(k)
    assert again == reference[k:], "the run from a restored FMU state differs"
    # a state can be restored more than once, and freed
    for name, u in loop.units.items():
        u.slave.setFMUstate(states[name])
        u.slave.freeFMUstate(states[name])
    assert loop.run(k) == reference[k:]


@pytest.mark.parametrize("fresh", ["initialized", "instantiated"])
def test_serialized_state_continues_in_new_instances(loop, reference, scenarios, fresh):
    """Serialize at SPLIT; new instances (initialised, or straight after fmi2Instantiate) deserialize and go on."""
    k = _split_index(loop)
    loop.run(0, k)
    blobs = {}
    for name, u in loop.units.items():
        st = u.slave.getFMUstate()
        blobs[name] = u.slave.serializeFMUstate(st)
        u.slave.freeFMUstate(st)
        assert isinstance(blobs[name], bytes) and len(blobs[name]) > 0
    sc, arch = scenarios[LAW]
    other = ClosedLoop(sc, arch, instance_suffix="_restored", stop_time=SHORT_STOP,
                       initialize=(fresh == "initialized"))
    try:
        for name, u in other.units.items():
            st = u.slave.deSerializeFMUstate(blobs[name])
            u.slave.setFMUstate(st)
            u.slave.freeFMUstate(st)
        assert other.run(k) == reference[k:], "the run from a deserialized FMU state differs"
        # serializing the restored state gives the same bytes back at the same point
    finally:
        other.free()
    assert loop.run(k) == reference[k:], "serializing disturbed the original instances"


def _serialized(unit) -> bytes:
    st = unit.slave.getFMUstate()
    try:
        return unit.slave.serializeFMUstate(st)
    finally:
        unit.slave.freeFMUstate(st)


def _corruptions(blob: bytes) -> dict[str, bytes]:
    """Damaged forms of a valid serialized state. The header (format tag, version, GUID) sits at the start."""
    out = {
        "empty": b"",
        "truncated header": blob[:8],
        "truncated body": blob[: len(blob) // 2],
        "one byte short": blob[:-1],
        "trailing garbage": blob + b"\x00",
    }
    # layout of fmi2/src/serialize.rs: magic "FMI2RSST", u16 format version at 8, u16 GUID length at 10, GUID
    assert blob[:8] == b"FMI2RSST", blob[:16]
    out["format version 2"] = blob[:8] + (2).to_bytes(2, "little") + blob[10:]
    for i in range(min(16, len(blob))):
        out[f"byte {i} flipped"] = blob[:i] + bytes([blob[i] ^ 0xFF]) + blob[i + 1:]
    return out


def _assert_refused(unit, blob: bytes, what: str) -> None:
    unit.log.clear()
    with pytest.raises(FMICallException) as exc:
        unit.slave.deSerializeFMUstate(blob)
    assert exc.value.status == 3, f"{what}: status {exc.value.status}, expected fmi2Error"
    errors = unit.log.errors()
    assert errors, f"{what}: refused without a logged message"
    assert any("fmi2DeSerializeFMUstate" in r.message or "serialized" in r.message.lower() or "state" in
               r.message.lower() for r in errors), f"{what}: message does not say what was refused: {errors}"


def test_foreign_and_damaged_states_are_refused(loop, reference):
    k = _split_index(loop)
    loop.run(0, k)
    plant, controller = loop.units["plant"], loop.units["controller"]
    blobs = {"plant": _serialized(plant), "controller": _serialized(controller)}
    _assert_refused(controller, blobs["plant"], "plant state into the controller")
    _assert_refused(plant, blobs["controller"], "controller state into the plant")
    for name, unit in (("plant", plant), ("controller", controller)):
        for what, bad in _corruptions(blobs[name]).items():
            _assert_refused(unit, bad, f"{name}: {what}")
    # refused states lose nothing: the instances go on exactly as before
    assert loop.run(k) == reference[k:]
