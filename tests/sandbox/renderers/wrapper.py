#!/usr/bin/env python3
# wrapper.py TRACER ARGS...: a correct renderer written as a Python wrapper around
# another program (the example tracer): the shape most users' renderers have.
import subprocess, sys
sys.exit(subprocess.run(sys.argv[1:]).returncode)
