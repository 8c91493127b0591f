"""Security set-up files for roadside networks, made with openssl (SECURITY.md). The command that writes them is
:mod:`drs_ros.cli.security`.

keystore: an SROS2 keystore for the enclaves of risk_node and v2x_bridge (``make keystore``); layout as
``ros2 security create_keystore`` + ``create_enclave`` make it, which rcl and
rmw_fastrtps look for under ``ROS_SECURITY_KEYSTORE``::

    keystore/public/{identity_ca,permissions_ca}.cert.pem
    keystore/private/{identity_ca,permissions_ca}.key.pem        (mode 0600)
    keystore/enclaves/drs/{risk_node,v2x_bridge}/identity_ca.cert.pem, permissions_ca.cert.pem,
        cert.pem, key.pem (0600), governance.p7s, permissions.p7s

Both CAs and the enclave keys are ECDSA on prime256v1. The governance document
(signed S/MIME by the permissions CA) refuses unauthenticated participants,
controls joining, reading and writing on every topic and encrypts discovery,
liveliness, metadata and data. Each enclave's permissions document grants its
subject exactly its node's topics (DDS names: ``rt/`` topics, ``rq/``/``rr/``
parameter services) and denies everything else. Using it needs a DDS built
with security; the PyPI Fast DDS is not.

tls-client / tls-server: Fast DDS profiles (FASTRTPS_DEFAULT_PROFILES_FILE) for
a TLS-over-TCP uplink: the roadside node connects out as the TLS client and
verifies the uplink's certificate against CA.pem; the uplink listens. Fast DDS
2.14 does not authenticate TLS clients, so never let a roadside node listen.
"""

from __future__ import annotations

import datetime as dt
import os
import subprocess
from collections.abc import Sequence
from pathlib import Path

from drs_ros.errors import DrsRosError

CURVE = "prime256v1"
NODE = "drs/risk_node"      # the node's fully qualified name (default namespace /drs), without the leading /
BRIDGE = "drs/v2x_bridge"

# Each node's DDS topics in its default namespace (ROS topic /a/b is DDS topic rt/a/b; a service's request
# and reply topics are rq/NODE/NAMERequest and rr/NODE/NAMEReply); every node logs and announces parameters.
PUBLISHED = ("rt/drs/risk", "rt/drs/markers", "rt/drs/risk_objects", "rt/drs/field_map", "rt/drs/conflicts",
             "rt/drs/map", "rt/diagnostics", "rt/rosout", "rt/parameter_events", f"rr/{NODE}/*Reply")
SUBSCRIBED = ("rt/drs/objects", "rt/drs/cam_objects", "rt/clock", f"rq/{NODE}/*Request")
BRIDGE_PUBLISHED = ("rt/drs/objects", "rt/diagnostics", "rt/rosout", "rt/parameter_events", f"rr/{BRIDGE}/*Reply")
BRIDGE_SUBSCRIBED = ("rt/drs/risk", "rt/drs/conflicts", "rt/drs/perceived_objects", "rt/clock",
                     f"rq/{BRIDGE}/*Request")
# Enclave -> (published, subscribed) grants: the nodes a keystore is made for.
ENCLAVES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    f"/{NODE}": (PUBLISHED, SUBSCRIBED), f"/{BRIDGE}": (BRIDGE_PUBLISHED, BRIDGE_SUBSCRIBED)}


class KeystoreError(DrsRosError, RuntimeError):
    """A security file cannot be made (it exists, a value is malformed, or openssl failed)."""


def _openssl(*args: str, stdin: bytes | None = None) -> bytes:
    res = subprocess.run(["openssl", *args], input=stdin, capture_output=True)
    if res.returncode != 0:
        raise KeystoreError(f"openssl {args[0]} failed: {res.stderr.decode(errors='replace').strip()}")
    return res.stdout


def _private_key(path: Path) -> None:
    # Created owner-only before openssl writes into it: the key is never readable by others, not even briefly.
    os.close(os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o600))
    _openssl("ecparam", "-name", CURVE, "-genkey", "-noout", "-out", str(path))


def _ca(directory: Path, name: str, days: int) -> tuple[Path, Path]:
    key, cert = directory / "private" / f"{name}.key.pem", directory / "public" / f"{name}.cert.pem"
    _private_key(key)
    _openssl("req", "-new", "-x509", "-key", str(key), "-out", str(cert), "-days", str(days), "-sha256",
             "-subj", f"/CN=drs_ros {name.replace('_', ' ')}", "-addext", "basicConstraints=critical,CA:TRUE",
             "-addext", "keyUsage=critical,digitalSignature,keyCertSign,cRLSign")
    return key, cert


def _smime_sign(document: bytes, key: Path, cert: Path, out: Path) -> None:
    out.write_bytes(_openssl("smime", "-sign", "-text", "-signer", str(cert), "-inkey", str(key), stdin=document))


def governance(domain: int) -> str:
    """The governance document (OMG DDS Security 1.1 schema)."""
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id>{domain}</id></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
"""


def permissions(subject: str, domain: int, not_before: dt.datetime, not_after: dt.datetime) -> str:
    """The permissions document: the topics of ``subject``'s node (:data:`ENCLAVES`), everything else denied."""
    published, subscribed = ENCLAVES[subject]
    def topics(names: Sequence[str]) -> str:
        return "".join(f"\n            <topic>{name}</topic>" for name in names)

    stamp = "%Y-%m-%dT%H:%M:%S"
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{subject}">
      <subject_name>CN={subject}</subject_name>
      <validity>
        <not_before>{not_before.strftime(stamp)}</not_before>
        <not_after>{not_after.strftime(stamp)}</not_after>
      </validity>
      <allow_rule>
        <domains><id>{domain}</id></domains>
        <publish>
          <topics>{topics(published)}
          </topics>
        </publish>
        <subscribe>
          <topics>{topics(subscribed)}
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
"""


def make_keystore(out: Path, enclaves: Sequence[str] = tuple(ENCLAVES), domain: int = 0, days: int = 365
                  ) -> Path:
    """Create the keystore with an enclave for each of ``enclaves`` (of :data:`ENCLAVES`); returns the first
    enclave's directory.

    Raises:
        KeystoreError: If ``out`` exists, an enclave is not a node's, or openssl fails.
    """
    if out.exists():
        raise KeystoreError(f"{out} exists; refusing to overwrite")
    unknown = [name for name in enclaves if name not in ENCLAVES]
    if unknown or not enclaves:
        raise KeystoreError(f"--enclave must be one or more of {', '.join(ENCLAVES)}, got "
                            f"{', '.join(unknown) or 'none'}")
    (out / "public").mkdir(parents=True)
    (out / "private").mkdir(mode=0o700)
    identity = _ca(out, "identity_ca", days)
    authority = _ca(out, "permissions_ca", days)
    directories = [_enclave(out, name, identity, authority, domain, days) for name in enclaves]
    return directories[0]


def _enclave(out: Path, enclave: str, identity: tuple[Path, Path], authority: tuple[Path, Path], domain: int,
             days: int) -> Path:
    """One enclave's directory: the CAs' certificates, its key and certificate, the signed documents."""
    (identity_key, identity_cert), (permissions_key, permissions_cert) = identity, authority
    directory = out / "enclaves" / enclave.strip("/")
    directory.mkdir(parents=True)
    for cert in (identity_cert, permissions_cert):
        (directory / cert.name).write_bytes(cert.read_bytes())
    key = directory / "key.pem"
    _private_key(key)
    # The common name is the enclave name itself (as sros2 makes it); openssl's -subj needs its slashes escaped.
    request = _openssl("req", "-new", "-key", str(key), "-subj", "/CN=" + enclave.replace("/", "\\/"))
    (directory / "cert.pem").write_bytes(_sign_request(request, identity_cert, identity_key, days))
    now = dt.datetime.now(dt.timezone.utc).replace(microsecond=0, tzinfo=None)
    _smime_sign(governance(domain).encode(), permissions_key, permissions_cert, directory / "governance.p7s")
    _smime_sign(permissions(enclave, domain, now, now + dt.timedelta(days=days)).encode(), permissions_key,
                permissions_cert, directory / "permissions.p7s")
    return directory


def _sign_request(request: bytes, ca_cert: Path, ca_key: Path, days: int) -> bytes:
    """The enclave certificate: the request signed by the identity CA (serial from random bits)."""
    serial = "0x" + os.urandom(16).hex()
    return _openssl("x509", "-req", "-CA", str(ca_cert), "-CAkey", str(ca_key), "-set_serial", serial, "-days",
                    str(days), "-sha256", stdin=request)


TLS_OPTIONS = ("DEFAULT_WORKAROUNDS", "SINGLE_DH_USE", "NO_SSLV2", "NO_SSLV3", "NO_TLSV1", "NO_TLSV1_1")


def _tcp_profile(name: str, tls: str, rtps: str, listen: int | None = None) -> str:
    options = "".join(f"<option>{o}</option>" for o in TLS_OPTIONS)
    ports = f"\n      <listening_ports><port>{listen}</port></listening_ports>" if listen is not None else ""
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>{name}</transport_id>
      <type>TCPv4</type>{ports}
      <tls>
        {tls}
        <options>{options}</options>
      </tls>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="{name}" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>{name}</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      {rtps}
    </rtps>
  </participant>
</profiles>
"""


def _locator(host: str, port: int) -> str:
    return (f"<locator><tcpv4><address>{host}</address><physical_port>{port}</physical_port><port>{port}</port>"
            "</tcpv4></locator>")


def tls_client_profile(ca: Path, host: str, port: int) -> str:
    """The roadside side: TCP only, connects to the uplink and verifies its certificate against ``ca``."""
    tls = (f"<verify_file>{ca.resolve()}</verify_file>\n        <verify_mode><verify>VERIFY_PEER</verify></verify_mode>"
           "\n        <handshake_role>CLIENT</handshake_role>")
    return _tcp_profile("drs_tls_client", tls, f"<builtin><initialPeersList>{_locator(host, port)}"
                                               "</initialPeersList></builtin>")


def tls_server_profile(cert: Path, key: Path, dh: Path, host: str, port: int) -> str:
    """The uplink side: listens on ``port`` with its certificate; accepts any TLS client (Fast DDS 2.14 cannot
    verify client certificates)."""
    tls = (f"<private_key_file>{key.resolve()}</private_key_file>\n        <cert_chain_file>{cert.resolve()}"
           f"</cert_chain_file>\n        <tmp_dh_file>{dh.resolve()}</tmp_dh_file>\n        <verify_mode><verify>"
           "VERIFY_NONE</verify></verify_mode>\n        <handshake_role>SERVER</handshake_role>")
    return _tcp_profile("drs_tls_server", tls, f"<builtin><metatrafficUnicastLocatorList>{_locator(host, port)}"
                                               "</metatrafficUnicastLocatorList></builtin>", listen=port)
