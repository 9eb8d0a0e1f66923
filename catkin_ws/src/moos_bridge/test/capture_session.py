#!/usr/bin/env python3
"""Record the raw bytes of a short session with a real MOOSDB, for test/data/.

usage: capture_session.py PORT OUT_FILE

Speaks the wire protocol by hand (no MOOS library): protocol string, handshake as an
asynchronous client named "capture", then one packet [timing, register X_DBL, register X_STR,
notify X_DBL=3.5, notify X_STR="a\\0b"], and records every packet the DB sends back for a
second. Each line of OUT_FILE is "<direction> <hex>" with direction "tx" or "rx".
"""
import socket
import struct
import sys
import time


def s(b):
    return struct.pack("<i", len(b)) + b


def msg(mtype, dtype, key, t, val=-1.0, text=b"", src=b"capture", mid=-1):
    body = struct.pack("<i", mid) + mtype + dtype + s(src) + s(b"") + s(b"") + s(key) + \
        struct.pack("<ddd", t, val, -1.0) + s(text)
    return struct.pack("<i", len(body) + 4) + body


def pkt(msgs):
    body = b"".join(msgs)
    return struct.pack("<ii", 9 + len(body), len(msgs)) + b"\0" + body


def read_pkt(sock):
    head = b""
    while len(head) < 4:
        c = sock.recv(4 - len(head))
        if not c:
            raise EOFError
        head += c
    n = struct.unpack("<i", head)[0]
    rest = b""
    while len(rest) < n - 4:
        c = sock.recv(n - 4 - len(rest))
        if not c:
            raise EOFError
        rest += c
    return head + rest


def main():
    port, out = int(sys.argv[1]), sys.argv[2]
    lines = []
    sock = socket.create_connection(("127.0.0.1", port), timeout=3)
    proto = b"ELKS CAN'T DANCE 2/8/10".ljust(32, b"\0")
    sock.sendall(proto)
    lines.append("tx " + proto.hex())
    hs = pkt([msg(b"i", b"S", b"asynchronous", time.time(), text=b"capture", src=b"")])
    sock.sendall(hs)
    lines.append("tx " + hs.hex())
    lines.append("rx " + read_pkt(sock).hex())
    t = time.time()
    p = pkt([msg(b"T", b"D", b"_async_timing", t, 0.0),
             msg(b"R", b"D", b"X_DBL", t, 0.0, mid=0),
             msg(b"R", b"D", b"X_STR", t, 0.0, mid=1),
             msg(b"N", b"D", b"X_DBL", t, 3.5, mid=2),
             msg(b"N", b"S", b"X_STR", t, text=b"a\0b", mid=3)])
    sock.sendall(p)
    lines.append("tx " + p.hex())
    sock.settimeout(1.5)
    try:
        while True:
            lines.append("rx " + read_pkt(sock).hex())
    except (socket.timeout, EOFError):
        pass
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
