#!/bin/sh
# The course runs `sh build.sh` in this folder before any case (golden/suite.json, "build").
set -e
g++ -O2 -std=c++17 -o raytracer tracer.cpp -lpng
