#!/usr/bin/env python3
"""check_timeline.py MTPSIM CONFIG START,END SCRATCH: runs `mtpsim run CONFIG --timeline` over the window and
checks the file against the Chrome Trace Event Format's rules and against the run's frames.csv.

Written apart from the writer (sim/pipeline/timeline.cpp), from the format's document: a JSON object with a
traceEvents array; phases X (complete: ts, dur >= 0), i (instant: scope t, p or g), s/f (flow start and
end, paired by id and cat), M (metadata); ts and dur in microseconds. It checks further that slices on one
track nest or are disjoint (how both viewers draw a thread), that each flow point lies inside a slice of its
track (what it binds to), that times are whole nanoseconds (the simulator's clock) inside the window, and
that every refresh of frames.csv in the window is there: its vblank, the photon of the reference line at
photon_time_ns showing frame_id, a scanout band of that refresh showing it, and the report sampled at
sensor_time_ns. Exits 0 when all hold, 1 with every failure listed."""
import csv
import decimal
import json
import os
import shutil
import subprocess
import sys
from collections import defaultdict
from decimal import Decimal

failures = []


def fail(msg):
    failures.append(msg)


def to_ns(us, what):
    """µs (exact decimal from the file) -> int ns; a fraction of a ns is a failure."""
    if not isinstance(us, (int, Decimal)):
        fail(f"{what}: not a number: {us!r}")
        return None
    ns = Decimal(us) * 1000
    if ns != ns.to_integral_value():
        fail(f"{what}: {us} µs is not a whole number of ns")
        return None
    return int(ns)


def check_format(doc, window):
    if not isinstance(doc, dict) or not isinstance(doc.get("traceEvents"), list):
        fail("the file is not an object with a traceEvents array")
        return []
    begin, end = window
    events = []
    for k, e in enumerate(doc["traceEvents"]):
        where = f"event {k} ({e.get('name')!r})"
        ph = e.get("ph")
        if ph not in ("X", "i", "s", "f", "M"):
            fail(f"{where}: phase {ph!r} is not one this writer should use")
            continue
        if not isinstance(e.get("pid"), int) or not isinstance(e.get("tid"), int):
            fail(f"{where}: pid and tid must be integers")
        if not isinstance(e.get("name"), str):
            fail(f"{where}: no name")
        if ph == "M":
            if e["name"] not in ("process_name", "thread_name", "thread_sort_index"):
                fail(f"{where}: unknown metadata")
            continue
        ts = to_ns(e.get("ts"), where + " ts")
        if ts is None:
            continue
        ev = dict(e, ts_ns=ts)
        if ph == "X":
            dur = to_ns(e.get("dur"), where + " dur")
            if dur is None:
                continue
            if dur < 0:
                fail(f"{where}: negative duration")
            ev["dur_ns"] = dur
        if ph == "i" and e.get("s") not in ("t", "p", "g"):
            fail(f"{where}: instant scope {e.get('s')!r}")
        if ph in ("s", "f") and ("id" not in e or "cat" not in e):
            fail(f"{where}: a flow event needs id and cat")
        if ph in ("X", "i") and not (begin <= ts < end):
            fail(f"{where}: starts at {ts} ns, outside the window [{begin}, {end})")
        events.append(ev)
    return events


def check_tracks(events, doc):
    named = {e["tid"] for e in doc["traceEvents"] if e.get("ph") == "M" and e.get("name") == "thread_name"}
    slices = defaultdict(list)
    for e in events:
        if e["tid"] not in named:
            fail(f"{e['name']!r}: its track {e['tid']} has no thread_name")
        if e["ph"] == "X":
            slices[e["tid"]].append((e["ts_ns"], e["ts_ns"] + e["dur_ns"], e["name"]))
    for tid, ss in slices.items():
        ss.sort(key=lambda s: (s[0], -s[1]))
        stack = []
        for b, en, name in ss:
            while stack and stack[-1][1] <= b:
                stack.pop()
            if stack and en > stack[-1][1]:
                fail(f"track {tid}: {name!r} [{b}, {en}] overlaps {stack[-1][2]!r} without nesting in it")
            stack.append((b, en, name))
    flows = defaultdict(list)
    for e in events:
        if e["ph"] in ("s", "f"):
            flows[(e["cat"], e["id"])].append(e)
            if not any(b <= e["ts_ns"] <= en for b, en, _ in slices[e["tid"]]):
                fail(f"flow {e['id']} {e['ph']}: at {e['ts_ns']} ns on track {e['tid']}, inside no slice")
    for key, pair in flows.items():
        phases = sorted(p["ph"] for p in pair)
        if phases != ["f", "s"]:
            fail(f"flow {key}: phases {phases}, not one s and one f")
        elif next(p for p in pair if p["ph"] == "s")["ts_ns"] > next(p for p in pair if p["ph"] == "f")["ts_ns"]:
            fail(f"flow {key}: ends before it starts")
    return slices, len(flows)


def thread_ids(doc):
    return {e["args"]["name"]: e["tid"] for e in doc["traceEvents"] if e.get("ph") == "M" and e["name"] == "thread_name"}


def check_against_frames(events, doc, frames_csv, window):
    begin, end = window
    tids = thread_ids(doc)
    by_tid = defaultdict(list)
    for e in events:
        by_tid[e["tid"]].append(e)
    vblanks = {e["args"]["refresh"]: e for e in by_tid[tids["vblanks"]] if e["ph"] == "X"}
    photons = {e["args"]["refresh"]: e for e in by_tid[tids["photons (reference line)"]]}
    bands = defaultdict(list)
    for e in by_tid[tids["scanout bands"]]:
        if e["ph"] == "X":
            bands[e["args"]["refresh"]].append(e)
    reports = {e["ts_ns"] for e in by_tid[tids["tracker reports"]] if e["ph"] == "X"}
    checked = 0
    with open(frames_csv, newline="") as f:
        for row in csv.DictReader(f):
            n, fid = int(row["refresh"]), int(row["frame_id"])
            vb, photon, sensor = int(row["vblank_ns"]), int(row["photon_time_ns"]), int(row["sensor_time_ns"])
            if not (begin <= vb < end):
                if n in vblanks:
                    fail(f"refresh {n}: a vblank event outside the window")
                continue
            checked += 1
            v = vblanks.get(n)
            if v is None or v["ts_ns"] != vb:
                fail(f"refresh {n}: no vblank event at {vb} ns")
            if begin <= photon < end:
                p = photons.get(n)
                if p is None or p["ts_ns"] != photon or p["args"]["frame_id"] != fid:
                    fail(f"refresh {n}: no photon of frame {fid} at {photon} ns (found {p})")
            if not any(b["args"]["frame_id"] == fid for b in bands.get(n, [])):
                fail(f"refresh {n}: no scanout band showing frame {fid}")
            if begin <= sensor < end and sensor not in reports:
                fail(f"refresh {n}: no tracker report sampled at {sensor} ns")
    if checked == 0:
        fail("no refresh of frames.csv lies in the window: nothing was compared")
    return checked


def main(argv):
    if len(argv) != 5:
        print(__doc__, file=sys.stderr)
        return 2
    mtpsim, config, window_text, scratch = argv[1:]
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    out, timeline = os.path.join(scratch, "results"), os.path.join(scratch, "timeline.json")
    cmd = [mtpsim, "run", config, "-q", "-o", out, "--timeline", timeline, "--timeline-window", window_text]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        print(f"mtpsim exited {run.returncode}: {run.stderr}", file=sys.stderr)
        return 1
    start, stop = (Decimal(x) for x in window_text.split(","))
    window = (int(start * 1_000_000_000), int(stop * 1_000_000_000))
    with open(timeline) as f:
        doc = json.load(f, parse_float=Decimal)
    events = check_format(doc, window)
    _, flows = check_tracks(events, doc)
    checked = check_against_frames(events, doc, os.path.join(out, "frames.csv"), window)
    if flows == 0:
        fail("no flow arrows")
    for msg in failures[:40]:
        print("FAIL:", msg)
    if len(failures) > 40:
        print(f"... {len(failures)} failures in all")
    print(f"{config}: {len(events)} events, {flows} flows, {checked} refreshes of frames.csv compared: "
          + ("ok" if not failures else "FAILED"))
    return 1 if failures else 0


if __name__ == "__main__":
    decimal.getcontext().prec = 40
    sys.exit(main(sys.argv))
