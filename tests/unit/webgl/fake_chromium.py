#!/usr/bin/env python3
"""A stand-in for headless Chromium behind --remote-debugging-pipe (runner_test.cpp).

fake_chromium.py MODE [chromium's arguments]: reads NUL-terminated JSON commands on
descriptor 3 and answers on descriptor 4 as Chromium does, then, per MODE:
  deliver   on Page.navigate, "downloads" RESULTS_BYTES as adsx-results.bin (into the
            downloadPath adsx set) and reports it complete
  exit      prints a last words line and exits 3 before answering anything
  silent    reads commands and never answers
  garbage   answers the first command with bytes that are not JSON
  error     answers Page.navigate with a protocol error
  error-first  as error in its first launch, as deliver in every later one
  slow-first   as deliver, but its first page takes 1.5 s
Each launch appends a line to the file $FAKE_LAUNCHES names, when it is set.
"""
import json
import os
import sys
import time

mode = sys.argv[1]
launches = os.environ.get("FAKE_LAUNCHES")
launch = 1
if launches:
    with open(launches, "a+") as f:
        f.seek(0)
        launch = len(f.readlines()) + 1
        f.write("launch\n")
if mode == "error-first":
    mode = "error" if launch == 1 else "deliver"
if mode == "exit":
    print("fake chromium: cannot open display", file=sys.stderr)
    sys.exit(3)
commands, answers = os.fdopen(3, "rb", buffering=0), os.fdopen(4, "wb", buffering=0)


def send(message):
    answers.write(json.dumps(message).encode() + b"\0")


downloads = None
buffer = b""
pages = 0
while True:
    chunk = commands.read(65536)
    if not chunk:
        sys.exit(0)  # adsx closed the pipe: end, as Chromium does
    buffer += chunk
    while b"\0" in buffer:
        text, buffer = buffer.split(b"\0", 1)
        command = json.loads(text)
        method, cid = command["method"], command["id"]
        if mode == "silent":
            continue
        if mode == "garbage":
            answers.write(b"{not json\0")
            continue
        if method == "Target.getTargets":
            send({"id": cid, "result": {"targetInfos": [{"type": "page", "targetId": "T1"}]}})
        elif method == "Target.createBrowserContext":
            send({"id": cid, "result": {"browserContextId": "C1"}})
        elif method == "Target.createTarget":
            send({"id": cid, "result": {"targetId": "T2"}})
        elif method == "Target.attachToTarget":
            send({"id": cid, "result": {"sessionId": "S1"}})
        elif method == "Browser.setDownloadBehavior":
            downloads = command["params"]["downloadPath"]
            send({"id": cid, "result": {}})
        elif method == "Page.navigate" and mode == "error":
            send({"id": cid, "error": {"code": -32000, "message": "Cannot navigate to invalid URL"}})
        elif method == "Page.navigate":
            pages += 1
            if mode == "slow-first" and pages == 1:
                time.sleep(1.5)
            send({"id": cid, "sessionId": "S1", "result": {"frameId": "T1"}})
            send({"method": "Runtime.exceptionThrown", "sessionId": "S1",
                  "params": {"exceptionDetails": {"text": "Uncaught", "exception": {"description": "TypeError: x is not a function\n    at page.js:1"}}}})
            with open(os.path.join(downloads, "G1"), "wb") as f:
                f.write(os.environ["RESULTS_BYTES"].encode())
            send({"method": "Browser.downloadWillBegin", "params": {"guid": "G1", "suggestedFilename": "adsx-results.bin"}})
            send({"method": "Browser.downloadProgress", "params": {"guid": "G1", "state": "inProgress"}})
            send({"method": "Browser.downloadProgress", "params": {"guid": "G1", "state": "completed"}})
        elif method == "Browser.close":
            sys.exit(0)
        else:
            send({"id": cid, "sessionId": command.get("sessionId"), "result": {}})
