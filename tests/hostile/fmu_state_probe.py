"""Run in a subprocess (a crash kills it, not pytest): hand an FMU's state functions handles and bytes it
did not make and print, as one JSON line, the status of each call and whether the instance still works.

    python -m tests.hostile.fmu_state_probe MODEL VERSION     (MODEL ClampPipe or EngineCasing, VERSION 2 or 3)
"""
from __future__ import annotations

import ctypes
import json
import os
import struct
import sys
import zlib

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

from classifier.fmu import fmu_path

ERROR = 3


class Instance:
    """One Co-Simulation instance of MODEL for FMI VERSION, initialized at 0 s; the calls by name."""

    def __init__(self, model: str, version: int, name: str):
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave
        path = str(fmu_path(version, model))
        md = read_model_description(path)
        d = extract(path)
        self.v = version
        if version == 2:
            self.s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                               instanceName=name)
            self.s.instantiate()
            self.s.setupExperiment(startTime=0.0)
            self.s.enterInitializationMode()
        else:
            self.s = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                               instanceName=name)
            self.s.instantiate()
            self.s.enterInitializationMode(startTime=0.0)
        self.s.exitInitializationMode()
        self.t = 0.0

    def call(self, name2: str, name3: str, *args):
        fn = getattr(self.s, name2 if self.v == 2 else name3)
        try:
            return 0, fn(*args)
        except FMICallException as exc:
            return int(exc.status), None

    def get(self):
        return self.call("getFMUstate", "getFMUState")

    def set(self, handle):
        return self.call("setFMUstate", "setFMUState", handle)[0]

    def free(self, handle):
        return self.call("freeFMUstate", "freeFMUState", handle)[0]

    def serialize(self, handle):
        return self.call("serializeFMUstate", "serializeFMUState", handle)

    def deserialize(self, blob: bytes):
        return self.call("deSerializeFMUstate", "deserializeFMUState", blob)[0]

    def deserialize_into(self, blob: bytes, handle) -> int:
        """The raw call with a non-NULL state to overwrite (fmpy always passes NULL)."""
        fn = getattr(self.s, "fmi2DeSerializeFMUstate" if self.v == 2 else "fmi3DeserializeFMUState")
        slot = ctypes.c_void_p(handle.value if isinstance(handle, ctypes.c_void_p) else handle)
        buf = ctypes.create_string_buffer(blob, len(blob)) if self.v == 2 else \
            (ctypes.c_ubyte * len(blob)).from_buffer_copy(blob)
        try:
            return int(fn(self.s.component, buf, len(blob), ctypes.byref(slot)))
        except FMICallException as exc:
            return int(exc.status)

    def steps(self, n: int = 5, h: float = 1e-3) -> bool:
        try:
            for _ in range(n):
                self.s.doStep(self.t, h)
                self.t += h
            return True
        except FMICallException:
            return False


def with_nan_field(blob: bytes, field_offset: int) -> bytes:
    """``blob`` with the double at ``field_offset`` (from the end of the header) set to NaN, CRC recomputed."""
    out = bytearray(blob)
    assert struct.unpack_from("<I", out, len(out) - 4)[0] == zlib.crc32(bytes(out[:-4])), "CRC is not CRC-32"
    struct.pack_into("<d", out, field_offset, float("nan"))
    struct.pack_into("<I", out, len(out) - 4, zlib.crc32(bytes(out[:-4])))
    return bytes(out)


def main(model: str, version: int) -> None:
    other_model = "EngineCasing" if model == "ClampPipe" else "ClampPipe"
    a = Instance(model, version, "a")
    b = Instance(model, version, "b")
    twin = Instance(model, 5 - version, "twin")               # the same model, the other FMI version
    stranger = Instance(other_model, version, "stranger")     # another FMU
    out = {}
    a.steps()
    _, own = a.get()
    _, blob = a.serialize(own)
    holder = ctypes.c_void_p(0)
    out["set_address_of_a_handle_variable"] = a.set(ctypes.c_void_p(ctypes.addressof(holder)))
    out["set_random_pointer"] = a.set(ctypes.c_void_p(0xDEADBEEF000))
    out["set_state_of_another_instance"] = a.set(b.get()[1])
    out["set_state_of_the_other_fmi_version"] = a.set(twin.get()[1])
    out["set_state_of_another_fmu"] = a.set(stranger.get()[1])
    _, gone = a.get()
    address = gone.value
    a.free(gone)                                             # fmpy sets its variable to NULL: keep the address
    out["set_freed_state"] = a.set(ctypes.c_void_p(address))
    out["free_foreign_pointer"] = a.free(ctypes.c_void_p(ctypes.addressof(holder)))    # must not crash
    ser_status, ser_bytes = a.serialize(ctypes.c_void_p(ctypes.addressof(holder)))
    out["serialize_foreign_handle"] = ser_status
    out["deserialize_what_a_foreign_handle_serialized"] = a.deserialize(ser_bytes) if ser_bytes else ERROR
    out["deserialize_random_bytes"] = a.deserialize(os.urandom(len(blob)))
    out["deserialize_truncated"] = a.deserialize(blob[:len(blob) // 2])
    out["deserialize_empty"] = a.deserialize(b"")
    out["deserialize_other_fmi_version"] = a.deserialize(twin.serialize(twin.get()[1])[1])
    out["deserialize_another_fmus_state"] = a.deserialize(stranger.serialize(stranger.get()[1])[1])
    header = len(blob) - 4 - ({"ClampPipe": 8 * 36 + 4 * 6, "EngineCasing": 8 * 14 + 4 * 3}[model])
    out["deserialize_nan_field_crc_recomputed"] = a.deserialize(with_nan_field(blob, header + 8 * 13))
    out["deserialize_into_a_foreign_handle"] = a.deserialize_into(blob, ctypes.addressof(holder))
    out["holder_untouched"] = holder.value in (None, 0)
    out["own_state_still_restores"] = a.set(own)
    out["still_steps"] = a.steps()
    _, blob2 = a.serialize(own)
    out["own_bytes_round_trip"] = blob2 == blob and a.deserialize(blob) == 0
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
