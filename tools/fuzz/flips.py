"""Byte flips and truncations: the harness's first generator."""


def flip(data, rng):
    """Byte flips (half of them near the ends, where HDF5 and zip keep their
    metadata), a truncation, or both. Returns (bytes, what was done)."""
    data = bytearray(data)
    how = rng.choice(("flip", "flip", "truncate", "both"))
    if how in ("flip", "both"):
        for _ in range(rng.randint(1, 8)):
            if rng.random() < 0.5:
                pos = rng.randrange(len(data))
            else:
                edge = min(len(data), 4096)
                pos = rng.randrange(edge) if rng.random() < 0.5 else len(data) - 1 - rng.randrange(edge)
            if rng.random() < 0.5:
                data[pos] ^= 1 << rng.randrange(8)
            else:
                data[pos] = rng.randrange(256)
    if how in ("truncate", "both"):
        del data[rng.randrange(1, len(data)):]
    return bytes(data), how
