"""Damage done to a serialized FMU state, one kind per test case, for the tests of the shared state framing
(fmu_src/common: magic, format version, length, CRC-32) that both models use."""

#: the kinds of damage, each refused by the FMU with its own log words
KINDS = ("truncate", "flip", "version", "magic")


def damaged(blob: bytes, kind: str, flip_at: int) -> bytes:
    """``blob`` with its last 9 bytes cut (truncate), one bit of byte ``flip_at`` flipped (flip), the format
    version byte set to 99 (version) or the magic overwritten (magic)."""
    out = bytearray(blob)
    if kind == "truncate":
        return bytes(out[:-9])
    if kind == "flip":
        out[flip_at] ^= 0x01
    elif kind == "version":
        out[4] = 99
    elif kind == "magic":
        out[0:4] = b"XXXX"
    else:
        raise ValueError(f"unknown damage {kind!r}")
    return bytes(out)
