"""``v2x_bridge`` without rclpy: its parameters, the CAM (and CPM) receivers, the DENM and CPM services, and the
pairing of each conflicts frame with the risk frame of the same stamp (the positions its DENMs carry). The rclpy
shell (:mod:`drs_ros.ros.v2x_bridge`) owns the sockets and the topics and hands this class what arrives."""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping
from typing import Any

from drs_ros.conflicts import Conflict
from drs_ros.model import VehicleFrame
from drs_ros.node_parameters import UNSET, ParameterTable, number, text
from drs_ros.v2x import codec, units
from drs_ros.v2x.cam import CamReceiver
from drs_ros.v2x.cpm import SENSOR_TYPES, Cpm, CpmReceiver, CpmService, CpmSettings
from drs_ros.v2x.denm import Denm, DenmService, DenmSettings
from drs_ros.v2x.errors import V2XError
from drs_ros.v2x.site import SiteFrame
from msg_adapters.types import NS_PER_S

RISK_FRAMES_KEPT = 50             # risk frames kept for the conflicts that arrive after them
PAIRING_WAIT_NS = 2 * NS_PER_S    # a conflicts frame waits this long (frame time) for its risk frame
CPM_MAX_PER_CALL = 200            # CPMs decoded in one tick at most (100 senders at twice the highest rate)

# name: (default, what it is). Declared up front; the read-only ones take effect at start, the rest live.
PARAMETERS: ParameterTable = {
    "origin_lat": (UNSET, number("site origin latitude (degree, WGS 84): the map frame's origin (required)",
                                 -90.0, 90.0, read_only=True)),
    "origin_lon": (UNSET, number("site origin longitude (degree, WGS 84) (required)", -180.0, 180.0,
                                 read_only=True)),
    "station_id": (1, number("this roadside unit's ITS station ID: the DENMs' sender and actionID (fixed while "
                             "its warnings are active)", 0, 4294967295, read_only=True)),
    "cam_port": (37001, number("UDP port the CAMs arrive on", 1, 65535, read_only=True)),
    "bind_address": ("127.0.0.1", text("address the CAM socket binds to (0.0.0.0: every interface, SECURITY.md)",
                                       read_only=True)),
    "denm_destination": ("127.0.0.1:37002", text("host:port the DENMs are sent to (empty: none sent)")),
    "btp_header": (False, text("CAMs arrive, and DENMs leave, behind a 4-byte BTP-B header (ports 2001, 2002)")),
    "denm_min_level": (3, number("lowest DRS level of the road user at risk that warns (1 caution, 2 warning, "
                                 "3 critical; a live change applies to new warnings)", 1, 3)),
    "transmission_interval": (1.0, number("seconds between the updates of an active DENM", 0.001, 10.0)),
    "relevance_distance": ("lessThan200m", text("the DENMs' relevance distance (ETSI RelevanceDistance name)")),
    "cam_timeout": (1.0, number("seconds without a CAM after which a station is dropped", 0.01, 60.0)),
    "rate_hz": (10.0, number("objects messages per second", 0.1, 100.0, read_only=True)),
    "frame_id": ("map", text("frame id of the objects (the site frame)")),
    "max_stations": (1000, number("stations kept at most (more are counted as cam_too_many_stations)", 1,
                                  1000000)),
    "cpm_destination": ("", text("host:port the Collective Perception Messages of perceived_objects are sent to "
                                 "(empty: none sent)")),
    "cpm_interval": (CpmSettings.interval_s, number("seconds between CPMs at least (T_GenCpm)", 0.1, 1.0)),
    "cpm_sensor_type": (CpmSettings.sensor_type, text("the CPMs' sensor type (ETSI SensorType name: "
                                                 + ", ".join(SENSOR_TYPES) + ")")),
    "cpm_sensor_range": (CpmSettings.sensor_range_m, number("radius of the CPMs' perception region (m)", 0.1, 409.5)),
    "cpm_max_bytes": (CpmSettings.max_bytes, number("longest CPM (bytes) before it is segmented", 200, 65535)),
    "cpm_objects": (False, text("CPMs of other stations, arriving on the CAM socket, become objects as CAMs do "
                                "(not joined with the CAM stations: a connected car another unit perceives is two "
                                "objects, docs/v2x.md)")),
}


def destination(value: str, name: str = "denm_destination") -> tuple[str, int] | None:
    """A destination parameter (``denm_destination``, ``cpm_destination``) as (host, port); ``None`` for empty
    (nothing sent).

    Raises: V2XError unless it is ``host:port``.
    """
    if not value:
        return None
    host, sep, port = value.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise V2XError(f"{name} must be host:port, got {value!r}")
    return host, int(port)


def _site(values: Mapping[str, Any]) -> SiteFrame:
    if values["origin_lat"] is UNSET or values["origin_lon"] is UNSET:
        raise V2XError("origin_lat and origin_lon (the site origin, degree) are required: "
                       "-p origin_lat:=48.1374 -p origin_lon:=11.5755")
    return SiteFrame(float(values["origin_lat"]), float(values["origin_lon"]))


def _denm_settings(values: Mapping[str, Any]) -> DenmSettings:
    return DenmSettings(int(values["station_id"]), int(values["denm_min_level"]),
                        float(values["transmission_interval"]), str(values["relevance_distance"]))


def cpm_settings(values: Mapping[str, Any]) -> CpmSettings:
    """The CPM service's settings of the bridge's parameters (``drs_bag replay`` takes the same)."""
    return CpmSettings(int(values["station_id"]), float(values["cpm_interval"]), str(values["cpm_sensor_type"]),
                       float(values["cpm_sensor_range"]), int(values["cpm_max_bytes"]))


class DenmBridge:
    """The bridge's state and rules (module docstring), driven by the shell's callbacks.

    Raises (constructor and :meth:`change`): V2XError naming the parameter that is wrong.
    """

    def __init__(self, values: Mapping[str, Any]) -> None:
        self.values = dict(values)
        self.site = _site(values)
        self.receiver = CamReceiver(self.site, float(values["cam_timeout"]), bool(values["btp_header"]),
                                    int(values["max_stations"]))
        self.denms = DenmService(self.site, _denm_settings(values))
        self.destination = destination(str(values["denm_destination"]))
        self.cpms = CpmService(self.site, cpm_settings(values))
        self.cpm_destination = destination(str(values["cpm_destination"]), "cpm_destination")
        self.cpm_receiver = CpmReceiver(self.site, float(values["cam_timeout"]))
        self.period_ns = round(NS_PER_S / float(values["rate_hz"]))
        self.counters: Counter[str] = Counter()
        self._risk: dict[int, dict[int, tuple[float, float]]] = {}
        self._waiting: list[tuple[int, list[Conflict], list[Conflict]]] = []   # frames whose risk frame is due

    @property
    def frame_id(self) -> str:
        return str(self.values["frame_id"])

    def change(self, changes: Mapping[str, Any]) -> None:
        """A live change of the parameters that are not read-only: checked all together, then applied."""
        values = {**self.values, **changes}
        settings, sent_to = _denm_settings(values), destination(str(values["denm_destination"]))
        cpms, cpms_to = cpm_settings(values), destination(str(values["cpm_destination"]), "cpm_destination")
        # The last check: it applies the receiver's settings only once they are all valid.
        self.receiver.configure(float(values["cam_timeout"]), bool(values["btp_header"]), int(values["max_stations"]))
        self.values, self.destination, self.cpm_destination = values, sent_to, cpms_to
        self.denms.settings, self.cpms.settings = settings, cpms
        self.cpm_receiver.timeout_ms = self.receiver.timeout_ms

    # --- CAMs in ---------------------------------------------------------------------------------

    def receive(self, datagrams: Iterable[bytes], now_ns: int) -> None:
        """Take the datagrams that arrived by ``now_ns`` (node time): CAMs, and CPMs (ITS message id cpm)."""
        now = units.timestamp_its(now_ns / NS_PER_S)
        cams, cpms = [], 0
        for datagram in datagrams:
            payload = self._cpm_payload(datagram)
            if payload is None:
                cams.append(datagram)
            elif not self.values["cpm_objects"]:
                self.counters["cpm_ignored"] += 1
            elif cpms >= CPM_MAX_PER_CALL:      # decoding is the costly part: a flood is counted, not decoded
                self.cpm_receiver.counts["flood"] += 1
            else:
                self.cpm_receiver.receive(payload, now)
                cpms += 1
        self.receiver.receive_many(cams, now)

    def _cpm_payload(self, datagram: bytes) -> bytes | None:
        """The CPM a datagram holds (behind the BTP-B header to the CPM port where ``btp_header``); ``None``: not
        a CPM (the CAM receiver takes it, and refuses what it is not)."""
        try:
            if self.values["btp_header"]:
                return codec.without_btp("cpm", datagram)
            return datagram if codec.header(datagram)["messageID"] == codec.MESSAGE_ID["cpm"] else None
        except V2XError:        # too short, or to another port than the CPM's
            return None

    def frame(self, stamp_ns: int) -> VehicleFrame:
        """The stations heard within ``cam_timeout``, moved on to ``stamp_ns``, then the objects of the CPMs heard
        (``cpm_objects``)."""
        now = units.timestamp_its(stamp_ns / NS_PER_S)
        stations = self.receiver.frame(now)
        if not self.values["cpm_objects"]:
            return stations
        return stations.concat(self.cpm_receiver.frame(now, stations.id))

    # --- CPMs out --------------------------------------------------------------------------------

    def perceived(self, stamp_ns: int, frame: VehicleFrame) -> list[Cpm]:
        """A frame of the unit's perceived objects arrived: its CPMs, where due (:class:`CpmService`)."""
        return self.cpms.update(stamp_ns / NS_PER_S, frame)

    def cpm_datagram(self, cpm: Cpm) -> bytes:
        """A CPM as it leaves (behind the BTP-B header where asked)."""
        return codec.with_btp("cpm", cpm.uper) if self.values["btp_header"] else cpm.uper

    def on_grid(self, now_ns: int) -> int:
        """``now_ns`` down to the publishing period's grid (the objects' stamp)."""
        return now_ns // self.period_ns * self.period_ns

    # --- DENMs out -------------------------------------------------------------------------------

    def risk(self, stamp_ns: int, positions: dict[int, tuple[float, float]]) -> list[Denm]:
        """A risk frame arrived: its road users' positions; the DENMs of the conflicts frames now paired."""
        self._risk[stamp_ns] = positions
        while len(self._risk) > RISK_FRAMES_KEPT:
            del self._risk[min(self._risk)]
        return self._flush(stamp_ns)

    def conflicts(self, stamp_ns: int, open_events: list[Conflict], closed: list[Conflict]) -> list[Denm]:
        """A conflicts frame arrived; its DENMs once its risk frame is here (or overdue)."""
        self._waiting.append((stamp_ns, open_events, closed))
        return self._flush(max(self._risk, default=0))

    def _flush(self, newest_risk_ns: int) -> list[Denm]:
        """The waiting conflicts frames as DENMs, in stamp order, each with its risk frame's positions (or
        without, once that frame is ``PAIRING_WAIT_NS`` overdue); a frame without open events (one that only
        ends events, as risk_node's when its input went silent) needs no positions and does not wait."""
        self._waiting.sort(key=lambda item: item[0])
        out: list[Denm] = []
        while self._waiting:
            stamp, open_now = self._waiting[0][0], self._waiting[0][1]
            if stamp not in self._risk and open_now and newest_risk_ns - stamp < PAIRING_WAIT_NS:
                break
            if stamp not in self._risk and open_now:
                self.counters["denm_frames_without_risk"] += 1
            _, open_events, closed = self._waiting.pop(0)
            out.extend(self.denms.update(stamp / NS_PER_S, open_events, closed, self._risk.get(stamp, {})))
        return out

    def finish(self, now_ns: int) -> list[Denm]:
        """The bridge stops: cancel the active warnings."""
        return self.denms.finish(now_ns / NS_PER_S)

    def datagram(self, denm: Denm) -> bytes:
        """A DENM as it leaves (behind the BTP-B header where asked)."""
        return codec.with_btp("denm", denm.uper) if self.values["btp_header"] else denm.uper

    def diagnostics(self) -> tuple[str, dict[str, str]]:
        """(message, values by key) for ``/diagnostics``."""
        values = {"stations": str(self.receiver.stations), "denm_active": str(self.denms.active),
                  **{f"cam_{k}": str(v) for k, v in sorted(self.receiver.counts.items())},
                  **{f"cpm_in_{k}": str(v) for k, v in sorted(self.cpm_receiver.counts.items())},
                  **{f"cpm_{k}": str(v) for k, v in sorted(self.cpms.sent.items())},
                  **{k: str(v) for k, v in sorted(self.counters.items())}}
        refused = sum(self.receiver.counts[k] for k in self.receiver.counts if k not in ("accepted",))
        return f"{self.receiver.stations} stations, {refused} datagrams refused or noted", values


__all__ = ["PARAMETERS", "DenmBridge", "destination"]
