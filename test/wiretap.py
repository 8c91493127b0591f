"""Test helper process: record every frame on the loopback interface (a wiretap; needs root, as in the tests'
private network namespace).

    python -m test.wiretap CAPTURE_FILE

Appends the raw bytes of every frame seen on ``lo`` to CAPTURE_FILE until killed; CAPTURE_FILE exists once the
tap is bound.
"""

from __future__ import annotations

import socket
import sys

ETH_P_ALL = 0x0003


def main() -> None:
    tap = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(ETH_P_ALL))
    tap.bind(("lo", 0))
    with open(sys.argv[1], "ab", buffering=0) as out:
        # Bound and capturing: the file's existence says so to whoever waits for the tap.
        while True:
            out.write(tap.recv(1 << 16))


if __name__ == "__main__":
    main()
