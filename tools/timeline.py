#!/usr/bin/env python3
"""Prints the state-machine timeline of a run folder's cycles.csv: one line per state change or
step, plus one every PERIOD seconds if given.  usage: timeline.py RUN_DIR [PERIOD] [COLUMN...]"""
import csv
import sys

cols = ["time_s", "state", "stance", "steps", "hlip_p_m", "hlip_v_mps", "step_length_m",
        "pitch_rad", "base_z_m", "base_xd_mps", "foot_force_right_N", "foot_force_left_N",
        "ik_error", "fault_flags"] + sys.argv[3:]
period = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
prev, last_t = None, -1e9
for r in csv.DictReader(open(sys.argv[1] + "/cycles.csv")):
    key = (r["state"], r["stance"], r["steps"])
    t = float(r["time_s"])
    if key != prev or (period > 0 and t - last_t >= period - 1e-9):
        print(" ".join(f"{k.replace('_rad','').replace('foot_force_','F')}={float(r[k]):.4g}" for k in cols))
        prev, last_t = key, t
