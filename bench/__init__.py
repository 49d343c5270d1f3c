"""`make bench`: the cost of the stabilizer FMU and of the co-simulation, measured the way a
real-time engineer would (see bench/__main__.py; figures only, never a pass/fail on a timing).

    python -m bench --fmu build/HRP4CStabilizer.fmu --out build/bench
"""
