"""ETSI ITS units and times (TS 102 894-2 V1.3.1) <-> SI values of drs_ros.

Each ETSI quantity is an integer in a fixed unit, with one value meaning *unavailable* (and for some, one
meaning *out of range*); :data:`UNAVAILABLE` lists the ones drs_ros reads. The conversions round to the
nearest unit and clamp to the range that is not one of those special values.

Time: ``TimestampIts`` counts milliseconds since 2004-01-01T00:00:00.000 UTC *including* the leap seconds
inserted since (the standard's example: 2007-01-01T00:00:00.000 UTC is 94 694 401 000, one leap second in
2005); ``generationDeltaTime`` is ``TimestampIts`` modulo 65 536 (a wrap every 65.536 s).
"""

from __future__ import annotations

import math

ITS_EPOCH_UNIX_S = 1072915200          # 2004-01-01T00:00:00 UTC in Unix time (which counts no leap seconds)
# The Unix times (s) of the first second after each leap second inserted since 2004 (IERS Bulletin C; none
# has been announced since the one at the end of 2016, up to this release: a new one goes at the end).
LEAP_SECONDS_UNIX_S = (1136073600, 1230768000, 1341100800, 1435708800, 1483228800)
GENERATION_DELTA_MODULUS = 65536
TIMESTAMP_ITS_MAX = 4398046511103

# ETSI values meaning "unavailable" (and "out of range" where the type has one).
UNAVAILABLE = {"latitude": 900000001, "longitude": 1800000001, "heading": 3601, "speed": 16383,
               "length": 1023, "width": 62, "acceleration": 161, "semi_axis": 4095, "altitude": 800001}
OUT_OF_RANGE = {"length": 1022, "width": 61, "semi_axis": 4094}
# Confidences (95 %): SpeedConfidence (0.01 m/s) and HeadingConfidence (0.1 degree) say "out of range" at 126 and
# "unavailable" at 127, SemiAxisLength (0.01 m) at 4094 and 4095.
CONFIDENCE_UNAVAILABLE = {"speed": 127, "heading": 127, "semi_axis": 4095}
CONFIDENCE_OUT_OF_RANGE = {"speed": 126, "heading": 126, "semi_axis": 4094}
CONFIDENCE_UNITS = {"speed": 100.0, "heading": 10.0, "semi_axis": 100.0}     # per m/s, degree, m
MICRODEGREE_TENTHS = 1e7              # latitude, longitude: units of 0.1 microdegree per degree
HEADING_UNITS = 10.0                  # 0.1 degree, clockwise from north
SPEED_UNITS = 100.0                   # 0.01 m/s
SIZE_UNITS = 10.0                     # 0.1 m (vehicle length and width)
ACCELERATION_UNITS = 10.0             # 0.1 m/s^2


def timestamp_its(unix_s: float) -> int:
    """``TimestampIts`` (ms) of a Unix time (s) at or after the ITS epoch.

    A time before 2004 cannot be a ``TimestampIts``: such a time (a recording's own clock, as bags converted
    from datasets have, starting near 0) is read as seconds since the ITS epoch, so that its messages stay
    in the order and at the spacing of the recording (docs/v2x.md, Times).
    """
    if unix_s < ITS_EPOCH_UNIX_S:
        return round(unix_s * 1000.0)
    leaps = sum(unix_s >= leap for leap in LEAP_SECONDS_UNIX_S)
    return round((unix_s - ITS_EPOCH_UNIX_S + leaps) * 1000.0)


def unix_time(its_ms: int) -> float:
    """The Unix time (s) of a ``TimestampIts`` (the inverse of :func:`timestamp_its` from 2004 on)."""
    leaps = sum(its_ms >= (leap - ITS_EPOCH_UNIX_S + k + 1) * 1000 for k, leap in enumerate(LEAP_SECONDS_UNIX_S))
    return ITS_EPOCH_UNIX_S + its_ms / 1000.0 - leaps


def generation_delta_time(its_ms: int) -> int:
    """A CAM's ``generationDeltaTime``: its generation ``TimestampIts`` modulo 65 536."""
    return its_ms % GENERATION_DELTA_MODULUS


def generation_time(delta: int, reference_its_ms: int) -> int:
    """The ``TimestampIts`` nearest ``reference_its_ms`` (the time of reception) whose ``generationDeltaTime``
    is ``delta``: within 32.768 s either side, so a sender's clock a little ahead of ours does not read as
    65.5 s old, and the wrap-around at 65 536 is crossed both ways."""
    half = GENERATION_DELTA_MODULUS // 2
    return reference_its_ms - ((reference_its_ms - delta + half) % GENERATION_DELTA_MODULUS - half)


def _units(value: float, per_unit: float, lo: int, hi: int) -> int:
    return int(min(max(round(value * per_unit), lo), hi))


def degrees_to_etsi(degrees: float) -> int:
    """Latitude or longitude (degree) in 0.1 microdegree."""
    return round(degrees * MICRODEGREE_TENTHS)


def heading_to_etsi(yaw: float) -> int:
    """ETSI heading (0.1 degree clockwise from north, 0..3599) of an ENU yaw (rad, counter-clockwise from east)."""
    return round(((90.0 - math.degrees(yaw)) % 360.0) * HEADING_UNITS) % 3600


def heading_from_etsi(value: int) -> float:
    """ENU yaw (rad, in (-pi, pi]) of an ETSI heading value."""
    yaw = math.radians(90.0 - value / HEADING_UNITS)
    return math.atan2(math.sin(yaw), math.cos(yaw))


def speed_to_etsi(v: float) -> int:
    """Speed (m/s) in 0.01 m/s, 0..16382."""
    return _units(abs(v), SPEED_UNITS, 0, UNAVAILABLE["speed"] - 1)


def length_to_etsi(length: float) -> int:
    """Vehicle length (m) in 0.1 m, 1..1022 (1022: out of range, 102.2 m or more)."""
    return _units(length, SIZE_UNITS, 1, OUT_OF_RANGE["length"])


def width_to_etsi(width: float) -> int:
    """Vehicle width (m) in 0.1 m, 1..61 (61: out of range, 6.1 m or more)."""
    return _units(width, SIZE_UNITS, 1, OUT_OF_RANGE["width"])


def acceleration_to_etsi(a: float) -> int:
    """Acceleration (m/s^2) in 0.1 m/s^2, -160..160."""
    return _units(a, ACCELERATION_UNITS, -160, 160)


def confidence_to_etsi(kind: str, value: float) -> int:
    """A confidence in SI units as its ETSI value (unavailable where NaN, out of range above the type's range)."""
    if math.isnan(value):
        return CONFIDENCE_UNAVAILABLE[kind]
    top = CONFIDENCE_OUT_OF_RANGE[kind]
    return int(min(max(round(value * CONFIDENCE_UNITS[kind]), 1), top))


def confidence_from_etsi(kind: str, value: int) -> float:
    """A stated confidence in SI units (m/s, degree, m); NaN where it is unavailable, +inf where out of range."""
    if value == CONFIDENCE_UNAVAILABLE[kind]:
        return math.nan
    if value == CONFIDENCE_OUT_OF_RANGE[kind]:
        return math.inf
    return value / CONFIDENCE_UNITS[kind]
