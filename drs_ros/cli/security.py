"""Security set-up files for roadside networks, made with openssl (SECURITY.md; what they hold:
:mod:`drs_ros.security`).

    python -m drs_ros.cli.security keystore --out keystore [--enclave /drs/risk_node ...] [--domain 0] [--days 365]
    python -m drs_ros.cli.security tls-client --ca CA.pem --uplink HOST:PORT --out profile.xml
    python -m drs_ros.cli.security tls-server --cert CERT.pem --key KEY.pem --dh DH.pem --listen HOST:PORT --out FILE

keystore: an SROS2 keystore with the enclaves of risk_node and v2x_bridge (``make keystore``; it needs a DDS built
with security, which the PyPI Fast DDS is not). tls-client / tls-server: Fast DDS profiles
(FASTRTPS_DEFAULT_PROFILES_FILE) for a TLS-over-TCP uplink: the roadside node connects out as the TLS client and
verifies the uplink's certificate against CA.pem; the uplink listens. Fast DDS 2.14 does not authenticate TLS
clients, so never let a roadside node listen.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from drs_ros.cli.common import parser, run
from drs_ros.security import (
    ENCLAVES,
    KeystoreError,
    make_keystore,
    tls_client_profile,
    tls_server_profile,
)

PROG = "drs_ros.cli.security"


def _address(text: str) -> tuple[str, int]:
    host, _, port = text.rpartition(":")
    if not host or not port.isdigit():
        raise KeystoreError(f"expected HOST:PORT, got {text!r}")
    return host, int(port)


def _write_new(path: Path, text: str) -> None:
    if path.exists():
        raise KeystoreError(f"{path} exists; refusing to overwrite")
    path.write_text(text)


def main(argv: Sequence[str] | None = None) -> int:
    ap = parser(PROG, __doc__ or "")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    p = sub.add_parser("keystore", help="SROS2 keystore for the enclaves of risk_node and v2x_bridge")
    p.add_argument("--out", type=Path, required=True, help="keystore directory to create (must not exist)")
    p.add_argument("--enclave", nargs="+", choices=tuple(ENCLAVES), default=list(ENCLAVES),
                   help=f"the nodes' enclaves (default all: {' '.join(ENCLAVES)})")
    p.add_argument("--domain", type=int, default=0, help="ROS_DOMAIN_ID the documents allow (default 0)")
    p.add_argument("--days", type=int, default=365, help="validity of certificates and permissions (default 365)")
    p = sub.add_parser("tls-client", help="Fast DDS profile: the roadside node as TLS client of the uplink")
    p.add_argument("--ca", type=Path, required=True, help="CA certificate that signed the uplink's certificate")
    p.add_argument("--uplink", required=True, help="the uplink's HOST:PORT")
    p.add_argument("--out", type=Path, required=True, help="profile file to create")
    p = sub.add_parser("tls-server", help="Fast DDS profile: the uplink's listening side")
    p.add_argument("--cert", type=Path, required=True, help="the uplink's certificate chain (PEM)")
    p.add_argument("--key", type=Path, required=True, help="its private key (PEM)")
    p.add_argument("--dh", type=Path, required=True, help="Diffie-Hellman parameters (PEM; openssl genpkey "
                   "-genparam -algorithm DH -pkeyopt group:ffdhe2048)")
    p.add_argument("--listen", required=True, help="HOST:PORT to listen on")
    p.add_argument("--out", type=Path, required=True, help="profile file to create")
    args = ap.parse_args(argv)
    if args.command == "keystore":
        make_keystore(args.out, args.enclave, args.domain, args.days)
        print(f"{PROG}: keystore {args.out}, enclaves {' '.join(args.enclave)} in {args.out / 'enclaves'}")
        for enclave in args.enclave:
            print(f"use: ROS_SECURITY_KEYSTORE={args.out} ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce "
                  f"ros2 run drs_ros {enclave.rsplit('/', 1)[-1]} --ros-args --enclave {enclave}")
    elif args.command == "tls-client":
        _write_new(args.out, tls_client_profile(args.ca, *_address(args.uplink)))
        print(f"{PROG}: {args.out}; use: FASTRTPS_DEFAULT_PROFILES_FILE={args.out} ros2 run drs_ros risk_node")
    else:
        _write_new(args.out, tls_server_profile(args.cert, args.key, args.dh, *_address(args.listen)))
        print(f"{PROG}: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(run(PROG, main))

