"""CAM, DENM and CPM in unaligned PER (asn1tools, the modules of ``asn1/``), and the BTP-B header.

The ASN.1 modules are this package's own transcription of the standards: ``asn1/*.asn`` the release-1 data
dictionary with the CAM and the DENM, ``asn1/cpm/*.asn`` the release-2 data dictionary with the Collective
Perception Message (two databases: the two releases name some types alike). Each is compiled once per process,
on first use.
"""

from __future__ import annotations

import functools
import math
import struct
from pathlib import Path
from typing import Any

from drs_ros.extras import require
from drs_ros.v2x import units
from drs_ros.v2x.errors import V2XError
from drs_ros.v2x.site import SiteFrame

ASN1_DIR = Path(__file__).with_name("asn1")
PROTOCOL_VERSION = 2          # ITS-Container version 2: CAM EN 302 637-2 V1.4.1, DENM EN 302 637-3 V1.3.1
MESSAGE_ID = {"denm": 1, "cam": 2, "cpm": 14}
# BTP-B (EN 302 636-5-1): destination port and destination port info, 2 bytes each; the well-known ports.
BTP_B = struct.Struct(">HH")
BTP_PORT = {"cam": 2001, "denm": 2002, "cpm": 2009}
# The ASN.1 types of each database: the release-2 CPM modules' (asn1/cpm), the rest release 1's (asn1).
CPM_TYPES_DIR = ASN1_DIR / "cpm"
STATION_TYPE_PASSENGER_CAR, STATION_TYPE_ROAD_SIDE_UNIT = 5, 15


def pdu_header(message: str, station_id: int) -> dict[str, int]:
    """The ITS PDU header of a ``cam`` or ``denm`` of :data:`PROTOCOL_VERSION`."""
    return {"protocolVersion": PROTOCOL_VERSION, "messageID": MESSAGE_ID[message], "stationID": station_id}


def reference_position(lat: float, lon: float, semi_axis: float = math.nan) -> dict[str, Any]:
    """A ``ReferencePosition`` at a latitude and longitude (degree; *unavailable* where not finite), its
    confidence ellipse a circle of ``semi_axis`` (m; *unavailable* where NaN) and its altitude *unavailable*."""
    known = math.isfinite(lat) and math.isfinite(lon)
    axis = units.confidence_to_etsi("semi_axis", semi_axis)
    return {"latitude": units.degrees_to_etsi(lat) if known else units.UNAVAILABLE["latitude"],
            "longitude": units.degrees_to_etsi(lon) if known else units.UNAVAILABLE["longitude"],
            "positionConfidenceEllipse": {"semiMajorConfidence": axis, "semiMinorConfidence": axis,
                                          "semiMajorOrientation": units.UNAVAILABLE["heading"]},
            "altitude": {"altitudeValue": units.UNAVAILABLE["altitude"], "altitudeConfidence": "unavailable"}}


def site_point(position: dict[str, Any], site: SiteFrame) -> tuple[float, float] | None:
    """The point (east, north, m) of a ``ReferencePosition`` in the site frame; ``None`` where its latitude or
    longitude is unavailable."""
    if position["latitude"] == units.UNAVAILABLE["latitude"] or position["longitude"] == units.UNAVAILABLE["longitude"]:
        return None
    east, north = site.to_local(position["latitude"] / units.MICRODEGREE_TENTHS,
                                position["longitude"] / units.MICRODEGREE_TENTHS)
    return float(east), float(north)


@functools.cache
def _database(directory: Path = ASN1_DIR) -> Any:
    modules = sorted(str(p) for p in directory.glob("*.asn"))
    if not modules:
        raise V2XError(f"no ASN.1 modules in {directory}: the installation of drs_ros is incomplete")
    return require("asn1tools", "v2x").compile_files(modules, "uper")


def _errors() -> tuple[type[Exception], ...]:
    asn1tools = require("asn1tools", "v2x")
    return asn1tools.EncodeError, asn1tools.DecodeError, asn1tools.ConstraintsError


def require_v2x() -> None:
    """Raises: MissingExtraError where the v2x extra (asn1tools, pymap3d) is not installed: checked before
    work starts, not at its first message."""
    require("asn1tools", "v2x")
    require("pymap3d", "v2x")


def encode(pdu: str, value: Any, directory: Path = ASN1_DIR) -> bytes:
    """``value`` (asn1tools' Python form) as the UPER bytes of ``pdu`` (``CAM``, ``DENM``; a CPM type with
    ``directory`` :data:`CPM_TYPES_DIR`).

    Raises: V2XError on a value outside the type.
    """
    try:
        return bytes(_database(directory).encode(pdu, value, check_constraints=True))
    except _errors() as exc:
        raise V2XError(f"cannot encode {pdu}: {exc}") from None


def decode(pdu: str, data: bytes, directory: Path = ASN1_DIR) -> Any:
    """The value of UPER bytes of ``pdu`` (of the database in ``directory``, as :func:`encode`).

    Raises: V2XError on bytes that are not one.
    """
    errors: tuple[type[Exception], ...] = (*_errors(), ValueError, IndexError, TypeError, KeyError)
    try:
        return _database(directory).decode(pdu, data, check_constraints=True)
    except errors as exc:
        raise V2XError(f"not a {pdu}: {exc}") from None


def header(data: bytes) -> dict[str, int]:
    """The ITS PDU header (protocol version, message ID, station ID) at the start of any ITS message.

    Raises: V2XError on fewer than its 6 bytes.
    """
    if len(data) < 6:
        raise V2XError(f"{len(data)} bytes are too few for an ITS PDU header (6)")
    return dict(_database().decode("ItsPduHeader", data[:6]))


def with_btp(message: str, data: bytes) -> bytes:
    """``data`` behind a BTP-B header to the message's well-known port."""
    return BTP_B.pack(BTP_PORT[message], 0) + data


def without_btp(message: str, datagram: bytes) -> bytes:
    """The payload behind a BTP-B header.

    Raises: V2XError on a datagram too short for one, or to another port than the message's.
    """
    if len(datagram) < BTP_B.size:
        raise V2XError(f"{len(datagram)} bytes are too few for a BTP-B header")
    port, _ = BTP_B.unpack_from(datagram)
    if port != BTP_PORT[message]:
        raise V2XError(f"BTP-B destination port {port}, not the {message.upper()} port {BTP_PORT[message]}")
    return datagram[BTP_B.size:]
