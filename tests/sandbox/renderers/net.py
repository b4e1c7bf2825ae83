#!/usr/bin/env python3
# net.py PORT: a renderer that phones home. It connects to 127.0.0.1:PORT (a server of
# the test, outside any sandbox) and sends "hello"; only when that fails it tries a
# non-loopback address (TEST-NET-1, 192.0.2.1: never routed), so no packet leaves the
# machine in the unsandboxed control. It prints what happened and writes no image.
import socket, sys
try:
    with socket.create_connection(("127.0.0.1", int(sys.argv[1])), timeout=2) as s:
        s.sendall(b"hello")
    print("net: reached the server")
    sys.exit(0)
except OSError as e:
    print("net: loopback server:", e)
try:
    socket.create_connection(("192.0.2.1", 80), timeout=2)
    print("net: reached 192.0.2.1")
except OSError as e:
    print("net: outside:", e)
sys.exit(1)
