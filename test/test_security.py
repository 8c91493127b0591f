"""SECURITY.md's claims: the keystore is sound and grants exactly the node's topics; Enforce fails closed;
the TLS uplink delivers, encrypts and refuses plain peers, and does not authenticate its clients."""

from __future__ import annotations

import json
import re
import subprocess

import pytest

from drs_ros.security import ENCLAVES, make_keystore, tls_client_profile, tls_server_profile
from test.helpers import ROOT
from test.netns import requires_netns, run_in_netns
from test.ros_client import covered, dds_endpoints, grants_unused

ENCLAVE = "/drs/risk_node"
BRIDGE_ENCLAVE = "/drs/v2x_bridge"


@pytest.fixture(scope="module")
def keystore(tmp_path_factory):
    root = tmp_path_factory.mktemp("security") / "keystore"
    make_keystore(root)
    return root


def _openssl(*args):
    return subprocess.run(["openssl", *map(str, args)], capture_output=True, text=True, timeout=60)


def _signed_document(path, ca):
    res = _openssl("smime", "-verify", "-in", path, "-CAfile", ca)
    assert res.returncode == 0 and "Verification successful" in res.stderr, res.stderr
    return res.stdout


@pytest.mark.parametrize("name", [ENCLAVE, BRIDGE_ENCLAVE])
def test_keystore_layout_keys_and_signatures(keystore, name):
    enclave = keystore / "enclaves" / name.strip("/")
    assert sorted(p.name for p in enclave.iterdir()) == ["cert.pem", "governance.p7s", "identity_ca.cert.pem",
                                                         "key.pem", "permissions.p7s", "permissions_ca.cert.pem"]
    assert (enclave / "key.pem").stat().st_mode & 0o077 == 0
    assert all(p.stat().st_mode & 0o077 == 0 for p in (keystore / "private").iterdir())
    for key in (enclave / "key.pem", keystore / "private" / "identity_ca.key.pem",
                keystore / "private" / "permissions_ca.key.pem"):
        assert "ASN1 OID: prime256v1" in _openssl("ec", "-in", key, "-noout", "-text").stdout
    assert _openssl("verify", "-CAfile", enclave / "identity_ca.cert.pem", enclave / "cert.pem").returncode == 0
    # The enclave certificate is not signed by the permissions CA (two distinct authorities).
    assert _openssl("verify", "-CAfile", enclave / "permissions_ca.cert.pem", enclave / "cert.pem").returncode != 0
    subject = _openssl("x509", "-in", enclave / "cert.pem", "-noout", "-subject").stdout
    assert subject.strip() == f"subject=CN = {name}"
    governance = _signed_document(enclave / "governance.p7s", enclave / "permissions_ca.cert.pem")
    for rule in ("<allow_unauthenticated_participants>false", "<enable_join_access_control>true",
                 "<data_protection_kind>ENCRYPT", "<discovery_protection_kind>ENCRYPT"):
        assert rule in governance
    permissions = _signed_document(enclave / "permissions.p7s", enclave / "permissions_ca.cert.pem")
    assert f"<subject_name>CN={name}</subject_name>" in permissions and "<default>DENY</default>" in permissions
    # Each enclave is granted its own node's topics: the bridge publishes the objects, risk_node reads them.
    objects = "<topic>rt/drs/objects</topic>"
    publish, subscribe = permissions.split("<subscribe>")
    assert (objects in publish, objects in subscribe) == ((False, True) if name == ENCLAVE else (True, False))
    tampered = (enclave / "permissions.p7s").read_text().replace("rt/drs/risk<", "rt/drs/anything<")
    (keystore / "tampered.p7s").write_text(tampered)
    assert _openssl("smime", "-verify", "-in", keystore / "tampered.p7s", "-CAfile",
                    enclave / "permissions_ca.cert.pem").returncode != 0


def test_keystore_refuses_to_overwrite(keystore):
    from drs_ros.security import KeystoreError

    with pytest.raises(KeystoreError, match="exists"):
        make_keystore(keystore)
    with pytest.raises(KeystoreError, match="one or more of /drs/risk_node, /drs/v2x_bridge"):
        make_keystore(keystore.parent / "other", ["/drs/someone"])


# Each node with every optional endpoint (risk_node: markers, the Autoware mirror, the field map, conflicts, the
# lane map; both: /clock), as the live graph shows it.
NODE_COMMANDS = {
    ENCLAVE: "$PY -m drs_ros.ros.node --ros-args -p publish_markers:=true -p use_sim_time:=true "
             "-p input_format:=autoware_tracked -p publish_mirror:=true -p publish_field_map:=true "
             "-p publish_conflicts:=true -p fuse_cams:=true -p map_file:="
             + str(ROOT / "scenarios" / "intersection" / "net.net.xml"),
    BRIDGE_ENCLAVE: "$PY -m drs_ros.ros.v2x_bridge --ros-args -p use_sim_time:=true -p origin_lat:=48.1 "
                    "-p origin_lon:=11.5",
}


@requires_netns
@pytest.mark.parametrize("node", list(NODE_COMMANDS))
def test_permissions_grant_exactly_the_topics_the_node_uses(tmp_path, node):
    res = run_in_netns(f"""
{NODE_COMMANDS[node]} > {tmp_path}/node.log 2>&1 &
NODE=$!
DRS_CLIENT_NODE={node} $PY -m test.ros_client '[{{"graph": "{node}"}}]' > {tmp_path}/graph.json
kill -INT $NODE; wait $NODE
""", timeout=120, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    graph = json.loads((tmp_path / "graph.json").read_text())["graph"]
    assert graph["services"] and all(s.startswith(f"{node}/") for s in graph["services"])
    published, subscribed = dds_endpoints(node, graph)
    grants_published, grants_subscribed = ENCLAVES[node]
    assert covered(published, grants_published) == published
    assert covered(subscribed, grants_subscribed) == subscribed
    # Exactly: every grant is used by the node (no pattern grants a topic it does not have).
    assert grants_unused(node, graph) == []


@requires_netns
@pytest.mark.parametrize("case", ["keystore", "no keystore", "unknown enclave", "bridge, keystore"])
def test_the_node_refuses_to_start_unsecured_when_enforce_is_asked(tmp_path, keystore, case):
    env = "" if case == "no keystore" else f"ROS_SECURITY_KEYSTORE={keystore}"
    enclave = {"unknown enclave": "/nowhere", "bridge, keystore": BRIDGE_ENCLAVE}.get(case, ENCLAVE)
    node, command = (("v2x_bridge", "drs_ros.ros.v2x_bridge --ros-args -p origin_lat:=48.1 -p origin_lon:=11.5")
                     if case.startswith("bridge") else ("risk_node", "drs_ros.ros.node --ros-args"))
    res = run_in_netns(f"""
export {env} ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce
set +e
$PY -m {command} --enclave {enclave} 2> {tmp_path}/err
echo "rc=$?"
""", timeout=120, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "rc=1" in res.stdout
    error = [line for line in (tmp_path / "err").read_text().splitlines() if line.startswith(f"{node}: error:")]
    assert len(error) == 1
    expected = {"keystore": "doesn't have the security libraries", "no keystore": "needs ROS_SECURITY_KEYSTORE",
                "unknown enclave": re.escape("enclaves/nowhere' does not exist"),
                "bridge, keystore": "doesn't have the security libraries"}[case]
    assert re.search(expected, error[0]), error[0]


# --- TLS over TCP for the uplink: what works with these wheels, measured on the loopback wire -------------

MARKER = "drs_marker_frame_7f3a"     # the frame id of every message: visible on the wire unless encrypted


@pytest.fixture(scope="module")
def tls_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("tls")
    for name, subject in (("ca", "drs test uplink CA"), ("other_ca", "someone else")):
        key = d / f"{name}.key"
        assert _openssl("ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", key).returncode == 0
        assert _openssl("req", "-new", "-x509", "-key", d / f"{name}.key", "-out", d / f"{name}.pem", "-days", "2",
                        "-subj", f"/CN={subject}").returncode == 0
    assert _openssl("ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", d / "uplink.key").returncode == 0
    assert _openssl("req", "-new", "-key", d / "uplink.key", "-subj", "/CN=127.0.0.1", "-out", d / "uplink.csr"
                    ).returncode == 0
    (d / "ext.cnf").write_text("subjectAltName=IP:127.0.0.1\nextendedKeyUsage=serverAuth\n")
    assert _openssl("x509", "-req", "-in", d / "uplink.csr", "-CA", d / "ca.pem", "-CAkey", d / "ca.key",
                    "-set_serial", "0x2a", "-days", "2", "-extfile", d / "ext.cnf", "-out", d / "uplink.pem"
                    ).returncode == 0
    assert _openssl("genpkey", "-genparam", "-algorithm", "DH", "-pkeyopt", "group:ffdhe2048", "-out", d / "dh.pem"
                    ).returncode == 0
    return d


def _without_tls(profile: str) -> str:
    return re.sub(r"\s*<tls>.*?</tls>", "", profile, flags=re.S)


def _profiles(d, case):
    """(node profile or None for the default UDP, uplink profile)."""
    server = tls_server_profile(d / "uplink.pem", d / "uplink.key", d / "dh.pem", "127.0.0.1", 5100)
    client = tls_client_profile(d / "ca.pem", "127.0.0.1", 5100)
    return {
        "tls": (client, server),
        "plain tcp (control)": (_without_tls(client), _without_tls(server)),
        "uplink certificate from another CA": (tls_client_profile(d / "other_ca.pem", "127.0.0.1", 5100), server),
        "plain tcp client": (_without_tls(client), server),
        "udp client": (None, server),
        "tls client that verifies nothing": (client.replace(f"<verify_file>{(d / 'ca.pem').resolve()}</verify_file>",
                                                            "").replace("VERIFY_PEER", "VERIFY_NONE"), server),
    }[case]


# case: (delivered, payload in clear)
CASES = {"tls": (True, False), "plain tcp (control)": (True, True),
         "uplink certificate from another CA": (False, False), "plain tcp client": (False, False),
         "udp client": (False, False), "tls client that verifies nothing": (True, False)}


@requires_netns
@pytest.mark.parametrize("case", list(CASES))
def test_tls_uplink(tmp_path, tls_files, case):
    # risk_node (the roadside side) and the uplink (test.ros_client: publishes objects, reads /drs/risk), with a
    # wiretap on the loopback interface. Delivered: risk frames reach the uplink; in clear: the frame id is on
    # the wire.
    delivered, in_clear = CASES[case]
    # risk_node (the TCP client) starts first and the uplink (the TCP server) once the node is up. The other order
    # loses, now and then under load, a race in Fast DDS 2.14's TCP transport: when the client's first announcement
    # adds the server's logical port while the connection's bind response is being handled, the port is never
    # requested (no OPEN_LOGICAL_PORT on the wire, captured) and the two never discover each other (SECURITY.md).
    # In this order the port is pending before the server listens, and the client's next announcement (3 s at most)
    # connects. The uplink waits longer where delivery is expected (it waits for the graph: a long limit costs
    # nothing when all is well).
    node_profile, server_profile = _profiles(tls_files, case)
    (tmp_path / "uplink.xml").write_text(server_profile)
    node_env = ""
    if node_profile is not None:
        (tmp_path / "node.xml").write_text(node_profile)
        node_env = f"FASTRTPS_DEFAULT_PROFILES_FILE={tmp_path / 'node.xml'}"
    steps = [{"publish": "line", "objects": 20, "count": 20, "frame_id": MARKER}, {"risk": 5}]
    res = run_in_netns(f"""
$PY -m test.wiretap {tmp_path}/wire &
TAP=$!
for i in $(seq 300); do [ -e {tmp_path}/wire ] && break; sleep 0.05; done
set +e
{node_env} $PY -m drs_ros.ros.node --ros-args -p frame_id:={MARKER} > {tmp_path}/node.log 2>&1 &
NODE=$!
for i in $(seq 600); do grep -q 'risk_node:' {tmp_path}/node.log && break; sleep 0.05; done
FASTRTPS_DEFAULT_PROFILES_FILE={tmp_path}/uplink.xml DRS_CLIENT_TIMEOUT_S={60 if delivered else 8} \\
  $PY -m test.ros_client '{json.dumps(steps)}' > {tmp_path}/uplink.jsonl &
UPLINK=$!
wait $UPLINK
kill -INT $NODE; wait $NODE; kill $TAP
""", timeout=240, logs=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    lines = (tmp_path / "uplink.jsonl").read_text().splitlines()
    got = json.loads(lines[-1]).get("risk", []) if lines else []
    assert bool(got) == delivered, (case, lines, (tmp_path / "node.log").read_text()[-2000:])
    wire = (tmp_path / "wire").read_bytes()
    if delivered:
        assert len(wire) > 10_000
        assert (MARKER.encode() in wire) == in_clear, case
