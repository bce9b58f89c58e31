"""The command line's speed ranges: km/h at the edge."""

from __future__ import annotations

import numpy as np

from aerotailor.errors import InputError

MAX_SPEEDS = 1000  # points of a speed range


def parse_speeds(text: str) -> np.ndarray:
    """'A:B:STEP' (km/h, B included; at most MAX_SPEEDS points) or a comma-separated list."""
    try:
        if ":" in text:
            start, stop, step = (float(v) for v in text.split(":"))
            if not np.all(np.isfinite([start, stop, step])) or step <= 0 or stop < start:
                raise ValueError
            count = np.floor((stop - start) / step * (1 + 1e-12)) + 1  # B included despite rounding
            if count > MAX_SPEEDS:
                raise InputError(f"--speeds {text!r}: {count:.0f} speeds, more than the {MAX_SPEEDS} a range may "
                                 "have (a larger STEP)")
            speeds = start + step * np.arange(int(count))
        else:
            speeds = np.array([float(v) for v in text.split(",")])
    except InputError:
        raise
    except ValueError:
        raise InputError(f"--speeds {text!r}: use A:B:STEP in km/h with 0 < A <= B and STEP > 0, or a list "
                         "V1,V2,...") from None
    if not np.all(np.isfinite(speeds)):
        raise InputError(f"--speeds {text!r}: speeds must be finite numbers (km/h)")
    if np.any(speeds <= 0):
        raise InputError(f"--speeds {text!r}: speeds must be positive (km/h)")
    return speeds
