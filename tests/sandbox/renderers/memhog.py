#!/usr/bin/env python3
# Touches 64 MiB more memory every few milliseconds, up to argv[1] MiB, then exits 0
# without an image.
import sys, time
held = []
for _ in range(int(sys.argv[1]) // 64):
    held.append(bytearray(b"x" * (64 << 20)))
    time.sleep(0.005)
print("memhog: held", len(held) * 64, "MiB")
