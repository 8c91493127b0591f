"""Cooperative Awareness Messages (EN 302 637-2 V1.4.1) <-> the vehicles of drs_ros.

A CAM's reference position is the centre of the vehicle's front side; drs_ros's objects are centroids, half a
length behind it along the heading. :func:`cam_value` builds the CAM of a vehicle state (for a V2X simulation,
the tests and the bench); :class:`CamReceiver` is the receiving side of ``v2x_bridge`` and of
``drs_bag convert --format cam``: it decodes datagrams, refuses what cannot be used (counted by reason),
keeps the last state of each station and gives the frame of the stations heard within ``cam_timeout``.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from drs_ros.defaults import CAR_LENGTH_M as CAR_LENGTH
from drs_ros.defaults import CAR_WIDTH_M as CAR_WIDTH
from drs_ros.model import VehicleFrame
from drs_ros.model.frame import (
    CLASS_BICYCLE,
    CLASS_CAR,
    CLASS_MOTORCYCLE,
    CLASS_PEDESTRIAN,
    CLASS_SIZE,
    CLASS_TRUCK,
    CLASS_UNKNOWN,
    VULNERABLE_CLASSES,
)
from drs_ros.v2x import codec, units
from drs_ros.v2x.errors import V2XError
from drs_ros.v2x.site import SiteFrame

# ETSI station types (TS 102 894-2 StationType: pedestrian 1, cyclist 2, moped 3, motorcycle 4, passengerCar 5, bus
# 6, lightTruck 7, heavyTruck 8, trailer 9) -> drs_ros road-user classes (drs_ros.model.frame); the rest unknown.
STATION_CLASS = {1: CLASS_PEDESTRIAN, 2: CLASS_BICYCLE, 3: CLASS_MOTORCYCLE, 4: CLASS_MOTORCYCLE, 5: CLASS_CAR,
                 6: CLASS_TRUCK, 7: CLASS_TRUCK, 8: CLASS_TRUCK, 9: CLASS_TRUCK}

# Why a datagram gave no state (counted; v2x_bridge reports them on /diagnostics as cam_<reason>).
REFUSALS = ("undecodable", "wrong_message_id", "unsupported_version", "not_a_vehicle", "unavailable_position",
            "unavailable_heading", "unavailable_speed", "generation_time_off", "duplicate", "out_of_order",
            "too_frequent", "position_jump", "too_many_stations", "flood")
# What was counted besides: a state made with an assumption, and stations dropped for silence.
NOTES = ("size_assumed", "acceleration_from_speed", "stale")
MIN_INTERVAL_MS = 50          # a station's CAMs closer in generation time are a flood (ETSI's minimum is 100 ms)
JUMP_M, JUMP_SPEED = 5.0, 10.0   # a CAM farther than JUMP_M + JUMP_SPEED * dt from its prediction is a jump


def counted(counts: Counter[str], outcome: str) -> str:
    """A receiver's outcome for one message, counted (accepted, or why not)."""
    counts[outcome] += 1
    return outcome


@dataclass(frozen=True)
class VehicleState:
    """What one CAM says, in the site frame and SI units: a centroid (m), heading ``yaw`` (rad, ENU), speed
    ``v`` (m/s; negative when driving backward), longitudinal acceleration ``a`` (m/s^2, NaN if unavailable),
    size (m), at the generation time ``its_ms`` (``TimestampIts``)."""

    station_id: int
    its_ms: int
    x: float
    y: float
    yaw: float
    v: float
    a: float
    length: float = CAR_LENGTH
    width: float = CAR_WIDTH
    station_type: int = codec.STATION_TYPE_PASSENGER_CAR
    size_assumed: bool = False      # the CAM's length or width was unavailable: the default car's is used
    # The CAM's stated 95 % confidences: the position ellipse's semi-major axis (m), speed (m/s), heading (degree);
    # NaN where unavailable, +inf where out of range.
    position_confidence: float = math.nan
    speed_confidence: float = math.nan
    heading_confidence: float = math.nan

    def at(self, its_ms: int) -> tuple[float, float]:
        """The centroid moved on to ``its_ms`` at constant velocity."""
        dt = (its_ms - self.its_ms) / 1000.0
        return self.x + self.v * math.cos(self.yaw) * dt, self.y + self.v * math.sin(self.yaw) * dt


def cam_value(state: VehicleState, site: SiteFrame) -> dict[str, Any]:
    """The CAM (asn1tools' form) of a state: basic and basic-vehicle high-frequency containers, with the state's
    position, speed and heading confidences (*unavailable* where NaN) and the others *unavailable*."""
    front_x = state.x + 0.5 * state.length * math.cos(state.yaw)
    front_y = state.y + 0.5 * state.length * math.sin(state.yaw)
    lat, lon = site.to_geodetic(front_x, front_y)
    a = 0.0 if math.isnan(state.a) else state.a
    vehicle = {
        "heading": {"headingValue": units.heading_to_etsi(state.yaw),
                    "headingConfidence": units.confidence_to_etsi("heading", state.heading_confidence)},
        "speed": {"speedValue": units.speed_to_etsi(state.v),
                  "speedConfidence": units.confidence_to_etsi("speed", state.speed_confidence)},
        "driveDirection": "backward" if state.v < 0 else "forward",
        "vehicleLength": {"vehicleLengthValue": units.length_to_etsi(state.length),
                          "vehicleLengthConfidenceIndication": "unavailable"},
        "vehicleWidth": units.width_to_etsi(state.width),
        "longitudinalAcceleration": {
            "longitudinalAccelerationValue": (units.UNAVAILABLE["acceleration"] if math.isnan(state.a)
                                              else units.acceleration_to_etsi(a)),
            "longitudinalAccelerationConfidence": 102},
        "curvature": {"curvatureValue": 1023, "curvatureConfidence": "unavailable"},
        "curvatureCalculationMode": "unavailable",
        "yawRate": {"yawRateValue": 32767, "yawRateConfidence": "unavailable"},
    }
    return {
        "header": codec.pdu_header("cam", state.station_id),
        "cam": {"generationDeltaTime": units.generation_delta_time(state.its_ms), "camParameters": {
            "basicContainer": {"stationType": state.station_type,
                               "referencePosition": codec.reference_position(float(lat), float(lon),
                                                                             state.position_confidence)},
            "highFrequencyContainer": ("basicVehicleContainerHighFrequency", vehicle)}},
    }


def encode_cam(state: VehicleState, site: SiteFrame) -> bytes:
    """The UPER bytes of :func:`cam_value`."""
    return codec.encode("CAM", cam_value(state, site))


def state_from_cam(cam: dict[str, Any], site: SiteFrame, reference_its_ms: int) -> VehicleState | str:
    """The state a decoded CAM gives, or the reason (:data:`REFUSALS`) it gives none; ``reference_its_ms`` is
    the time of reception, which places the 16-bit generation time. An unavailable length or width becomes the
    default car's (``size_assumed``), an unavailable acceleration ``NaN``."""
    if cam["header"]["messageID"] != codec.MESSAGE_ID["cam"]:
        return "wrong_message_id"
    if cam["header"]["protocolVersion"] != codec.PROTOCOL_VERSION:
        return "unsupported_version"
    params = cam["cam"]["camParameters"]
    kind, hf = params["highFrequencyContainer"]
    station_type = params["basicContainer"]["stationType"]
    if kind != "basicVehicleContainerHighFrequency" or station_type == codec.STATION_TYPE_ROAD_SIDE_UNIT:
        return "not_a_vehicle"
    pos = params["basicContainer"]["referencePosition"]
    front = codec.site_point(pos, site)
    if front is None:
        return "unavailable_position"
    heading = hf["heading"]["headingValue"]
    if heading == units.UNAVAILABLE["heading"]:
        return "unavailable_heading"
    speed = hf["speed"]["speedValue"]
    if speed == units.UNAVAILABLE["speed"] or (hf["driveDirection"] == "unavailable" and speed > 0):
        return "unavailable_speed"
    length_value = hf["vehicleLength"]["vehicleLengthValue"]
    width_value = hf["vehicleWidth"]
    # Unstated sizes: a car's (the docs' assumption), or the footprint of a person or a bicycle.
    assumed_length, assumed_width = (CLASS_SIZE[STATION_CLASS[station_type]]
                                     if STATION_CLASS.get(station_type) in VULNERABLE_CLASSES
                                     else (CAR_LENGTH, CAR_WIDTH))
    length = assumed_length if length_value == units.UNAVAILABLE["length"] else length_value / units.SIZE_UNITS
    width = assumed_width if width_value == units.UNAVAILABLE["width"] else width_value / units.SIZE_UNITS
    accel_value = hf["longitudinalAcceleration"]["longitudinalAccelerationValue"]
    yaw = units.heading_from_etsi(heading)
    front_x, front_y = front
    v = speed / units.SPEED_UNITS * (-1.0 if hf["driveDirection"] == "backward" else 1.0)
    return VehicleState(
        station_id=int(cam["header"]["stationID"]),
        its_ms=units.generation_time(int(cam["cam"]["generationDeltaTime"]), reference_its_ms),
        x=front_x - 0.5 * length * math.cos(yaw), y=front_y - 0.5 * length * math.sin(yaw),
        yaw=yaw, v=v, a=(math.nan if accel_value == units.UNAVAILABLE["acceleration"]
                         else accel_value / units.ACCELERATION_UNITS),
        length=length, width=width, station_type=int(station_type),
        size_assumed=units.UNAVAILABLE["length"] == length_value or units.UNAVAILABLE["width"] == width_value,
        position_confidence=units.confidence_from_etsi(
            "semi_axis", int(pos["positionConfidenceEllipse"]["semiMajorConfidence"])),
        speed_confidence=units.confidence_from_etsi("speed", int(hf["speed"]["speedConfidence"])),
        heading_confidence=units.confidence_from_etsi("heading", int(hf["heading"]["headingConfidence"])))


@dataclass
class _Station:
    state: VehicleState
    a: float          # the acceleration the object gets: the CAM's, or from the last two speeds


class CamReceiver:
    """The stations heard (module docstring): :meth:`receive` takes datagrams, :meth:`frame` gives the frame.

    Args:
        site: The site frame positions are placed in.
        cam_timeout: Seconds of generation time after which a station that sent nothing more is dropped.
        btp_header: Datagrams carry a BTP-B header before the CAM.
        max_stations: Stations kept at most; a new one beyond them is refused (``too_many_stations``).
        max_per_call: Datagrams decoded per :meth:`receive_many` call at most; the rest are counted as
            ``flood`` and dropped (decoding is the cost of a flood).
    """

    def __init__(self, site: SiteFrame, cam_timeout: float = 1.0, btp_header: bool = False,
                 max_stations: int = 1000, max_per_call: int = 2000) -> None:
        self.site = site
        self.configure(cam_timeout, btp_header, max_stations, max_per_call)
        self.counts: Counter[str] = Counter()
        self._stations: dict[int, _Station] = {}

    def configure(self, cam_timeout: float, btp_header: bool, max_stations: int, max_per_call: int = 2000) -> None:
        """The receiver's settings (the constructor's), also for a live change: checked, then applied.

        Raises: V2XError naming the setting that is out of range (nothing changed then).
        """
        if not cam_timeout > 0 or max_stations < 1 or max_per_call < 1:
            raise V2XError("cam_timeout must be > 0, max_stations and max_per_call >= 1")
        self.timeout_ms, self.btp_header = round(cam_timeout * 1000), btp_header
        self.max_stations, self.max_per_call = max_stations, max_per_call

    @property
    def stations(self) -> int:
        return len(self._stations)

    def receive_many(self, datagrams: Iterable[bytes], now_its_ms: int) -> None:
        """:meth:`receive` each, the first ``max_per_call`` of them; the rest are counted as ``flood``."""
        for k, datagram in enumerate(datagrams):
            if k < self.max_per_call:
                self.receive(datagram, now_its_ms)
            else:
                self.counts["flood"] += 1

    def receive(self, datagram: bytes, now_its_ms: int) -> str:
        """Take one datagram received at ``now_its_ms``; returns ``accepted`` or the refusal (counted)."""
        return counted(self.counts, self._take(datagram, now_its_ms))

    def _take(self, datagram: bytes, now_its_ms: int) -> str:
        try:
            payload = codec.without_btp("cam", datagram) if self.btp_header else datagram
            if codec.header(payload)["messageID"] != codec.MESSAGE_ID["cam"]:
                return "wrong_message_id"
            state = state_from_cam(codec.decode("CAM", payload), self.site, now_its_ms)
        except V2XError:
            return "undecodable"
        if isinstance(state, str):
            return state
        # Generated further from its reception than a station may stay silent: not this moment's state (a
        # clock far off, or reception times that are not times of this clock), and moving it on that far would
        # put the vehicle hundreds of metres from where it is.
        if abs(now_its_ms - state.its_ms) > self.timeout_ms:
            return "generation_time_off"
        known = self._stations.get(state.station_id)
        if known is None:
            if len(self._stations) >= self.max_stations:
                return "too_many_stations"
            self._stations[state.station_id] = _Station(state, state.a)
            return self._note_assumptions(state)
        return self._update(known, state)

    def _update(self, known: _Station, state: VehicleState) -> str:
        dt_ms = state.its_ms - known.state.its_ms
        if dt_ms == 0:
            return "duplicate"
        if dt_ms < 0:
            return "out_of_order"
        if dt_ms < MIN_INTERVAL_MS:
            return "too_frequent"
        px, py = known.state.at(state.its_ms)
        if math.hypot(state.x - px, state.y - py) > JUMP_M + JUMP_SPEED * dt_ms / 1000.0:
            return "position_jump"
        a = state.a
        if math.isnan(a):
            a = (state.v - known.state.v) / (dt_ms / 1000.0)
            self.counts["acceleration_from_speed"] += 1
        self._stations[state.station_id] = _Station(state, a)
        return self._note_assumptions(state)

    def _note_assumptions(self, state: VehicleState) -> str:
        self.counts["size_assumed"] += state.size_assumed
        return "accepted"

    def confidences(self, ids: np.ndarray) -> np.ndarray:
        """The stated confidences of the stations ``ids`` (rows: position m, speed m/s, heading degree; NaN where
        unavailable or the station unknown), for the fusion's gates."""
        out = np.full((len(ids), 3), np.nan)
        for k, sid in enumerate(ids.tolist()):
            station = self._stations.get(int(sid))
            if station is not None:
                st = station.state
                out[k] = (st.position_confidence, st.speed_confidence, st.heading_confidence)
        return out

    def frame(self, now_its_ms: int) -> VehicleFrame:
        """The stations heard within ``cam_timeout`` of ``now_its_ms``, moved on to it at constant velocity
        (stations older are dropped, counted as ``stale``). A station whose acceleration is unavailable
        appears from its second CAM on, with the acceleration of its last two speeds. A vehicle driving backward
        is an object heading the way it moves (drs_ros's speeds are along the heading, >= 0): yaw + pi, and its
        acceleration's sign turned with it."""
        for sid in [sid for sid, s in self._stations.items() if now_its_ms - s.state.its_ms > self.timeout_ms]:
            del self._stations[sid]
            self.counts["stale"] += 1
        ready = [s for s in self._stations.values() if not math.isnan(s.a)]
        ready.sort(key=lambda s: s.state.station_id)
        positions = [s.state.at(now_its_ms) for s in ready]
        return VehicleFrame.from_arrays(
            id=np.array([s.state.station_id for s in ready], np.uint32),
            x=[p[0] for p in positions], y=[p[1] for p in positions],
            yaw=[s.state.yaw if s.state.v >= 0 else math.remainder(s.state.yaw + math.pi, 2 * math.pi)
                 for s in ready],
            v=[abs(s.state.v) for s in ready], a=[s.a if s.state.v >= 0 else -s.a for s in ready],
            length=[s.state.length for s in ready], width=[s.state.width for s in ready],
            cls_=[STATION_CLASS.get(s.state.station_type, CLASS_UNKNOWN) for s in ready], validate=False)
