#!/usr/bin/env python3
"""Assembles the seed corpus of every fuzz target (fuzz/*_fuzz.cpp) under OUT/<target>/.

Seeds come from tests/data and experiments/ in the checkout, and from the real recordings in the shared
folder (SHARED/traces/public, see its README), cut down to a few kB each so they fit the fuzzers'
-max_len: the first rows of the CSV and libsurvive recordings, and from the Vive USB capture its
configuration readout, its first IMU reports and a small pcap of them. Nothing is written into the
checkout. Usage: fuzz_seeds.py SOURCE_DIR OUT_DIR [SHARED_DIR]"""
import glob
import gzip
import os
import shutil
import struct
import sys
import zlib

src, out = sys.argv[1], sys.argv[2]
shared = sys.argv[3] if len(sys.argv) > 3 else ''
public = os.path.join(shared, 'traces', 'public') if shared else ''
if public and not os.path.isdir(public):
    public = ''
traces = os.path.join(src, 'tests', 'data', 'traces')
hid = os.path.join(src, 'tests', 'data', 'hid')
regressions = os.path.join(src, 'tests', 'data', 'fuzz-regressions')
TARGETS = ['experiment_toml_fuzz', 'nasrabadi_fuzz', 'generic_csv_fuzz', 'generic_json_fuzz',
           'libsurvive_fuzz', 'euroc_fuzz', 'canonical_fuzz', 'usbmon_fuzz', 'vive_hid_fuzz',
           'vive_config_fuzz', 'obj_fuzz']
count = {t: 0 for t in TARGETS}


def put(target, name, data):
    d = os.path.join(out, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name.replace('/', '_').replace(' ', '_')), 'wb') as f:
        f.write(data)
    count[target] += 1


def copy(target, pattern):
    for p in sorted(glob.glob(pattern, recursive=True)):
        if os.path.isfile(p):
            with open(p, 'rb') as f:
                put(target, os.path.relpath(p, src), f.read())


def head_lines(data, n):
    return b''.join(data.splitlines(keepends=True)[:n])


# tests/data and experiments/
copy('experiment_toml_fuzz', os.path.join(src, 'experiments', '*.toml'))
copy('nasrabadi_fuzz', os.path.join(traces, 'nasrabadi*'))
copy('generic_csv_fuzz', os.path.join(traces, 'generic_*.csv'))
copy('generic_csv_fuzz', os.path.join(traces, 'generic_*.txt'))
copy('generic_csv_fuzz', os.path.join(traces, 'nasrabadi_ok.csv'))
copy('generic_json_fuzz', os.path.join(traces, 'generic_*.json'))
copy('generic_json_fuzz', os.path.join(traces, 'generic_*.jsonl*'))
copy('libsurvive_fuzz', os.path.join(traces, 'libsurvive_*'))
copy('euroc_fuzz', os.path.join(traces, 'euroc*.csv'))
copy('euroc_fuzz', os.path.join(traces, 'euroc', '**', '*.csv'))
copy('canonical_fuzz', os.path.join(traces, 'mtpsim_*'))
copy('usbmon_fuzz', os.path.join(hid, '*.pcap*'))
# Every regression input found so far, so each run starts from them.
for t in TARGETS:
    copy(t, os.path.join(regressions, t, '*'))

# Small hand-made seeds for layouts tests/data has no file of.
put('canonical_fuzz', 'pose.csv', b'# mtpsim-trace v1 pose\n# made by fuzz_seeds.py\nt_ns,qw,qx,qy,qz,px,py,pz\n'
    b'0,1,0,0,0,0,0,0\n10000000,0.9999,0.01,0,0,0.001,0,0\n20000000,0.9998,0.02,0,0,0.002,0,0\n')
put('canonical_fuzz', 'imu.csv', b'# mtpsim-trace v1 imu\nt_ns,ax_m_s2,ay_m_s2,az_m_s2,gx_rad_s,gy_rad_s,gz_rad_s\n'
    b'0,0.1,9.81,0,0.01,0,0\n1000000,0.1,9.81,0,0.01,0,0\n2000000,0.1,9.8,0,0.02,0,0\n')
# Experiments replaying the short traces experiment_toml_fuzz writes beside its input, in each format.
for fmt, name, extra in (('nasrabadi', 'nasrabadi.csv', ''), ('mtpsim', 'mtpsim.csv', ''),
                         ('libsurvive', 'libsurvive.rec', 'device = "T20"\naxes = "x,z,-y"\n'),
                         ('euroc', 'euroc.csv', 'on_sign_flip = "fix"\nmax_gap_ms = 0\n'),
                         ('generic', 'generic.csv', 'interpolation = "squad"\nextrapolation = "constant_velocity"\n'
                          '[motion.generic]\nlayout = "delimited"\ndelimiter = ","\ntime_unit = "s"\n'
                          'time_origin = "first_sample"\nrotation = "quaternion"\n')):
    put('experiment_toml_fuzz', 'trace_' + fmt + '.toml', (
        '[experiment]\nduration_s = 0.5\nwarmup_s = 0.1\n[motion]\nkind = "trace"\nformat = "%s"\n'
        'path = "%s"\non_too_short = "hold"\nstart_s = 0.05\n%s' % (fmt, name, extra)).encode())
put('experiment_toml_fuzz', 'trace_imu_fusion.toml', b'[experiment]\nduration_s = 0.3\n[motion]\nkind = "trace"\n'
    b'format = "generic"\npath = "generic.csv"\non_too_short = "hold"\n[tracker]\nkind = "imu_fusion"\n'
    b'[tracker.imu]\nrate_hz = 500\njitter_ms = 0.1\n[tracker.fusion]\nfilter = "mahony"\nintegral_gain = 0.1\n')
put('generic_json_fuzz', 'runs.json', b'{"runs": [{"samples": [{"t": 0, "e": {"x": 0, "y": 10, "z": 0}},'
    b' {"t": 0.01, "e": {"x": 1, "y": 11, "z": 0}}]}]}\n')
put('generic_csv_fuzz', 'plain.csv', b't,qw,qx,qy,qz\n0,1,0,0,0\n0.01,0.9999,0,0.0141,0\n0.02,0.9996,0,0.0283,0\n')
put('vive_config_fuzz', 'small.json', b'{"acc_bias": [0.1, 0.2, 0.3], "acc_scale": [1, 1, 1], '
    b'"gyro_bias": [0, 0, 0], "gyro_scale": [1, 1, 1], "device_serial_number": "LHR-1", "model_number": "Vive"}')
small = zlib.compress(b'{"acc_bias": [0.1, 0.2, 0.3], "model_number": "Vive MV"}')
put('vive_config_fuzz', 'small.chunks', b''.join(bytes([0x11, len(small[i:i + 62])]) + small[i:i + 62] +
                                               bytes(62 - len(small[i:i + 62])) for i in range(0, len(small), 62)))


def vive_record(report, dt_us):
    return bytes([len(report)]) + struct.pack('<H', min(dt_us, 0xFFFF)) + report


# The shared recordings, cut down.
if public:
    for p in sorted(glob.glob(os.path.join(public, 'nasrabadi2019', 'Traces', '*', '*.csv'))):
        with open(p, 'rb') as f:
            h = head_lines(f.read(), 60)
        put('nasrabadi_fuzz', os.path.basename(p), h)
        put('generic_csv_fuzz', 'nasrabadi_' + os.path.basename(p), h)
    put('nasrabadi_fuzz', 'head.csv.gz', gzip.compress(h, mtime=0))
    rec = os.path.join(public, 'libsurvive-extras-data', 'tests', 'index-yank-up-down.rec.gz')
    if os.path.isfile(rec):
        with gzip.open(rec, 'rb') as f:
            text = f.read()
        lines = text.splitlines(keepends=True)
        put('libsurvive_fuzz', 'index_head.rec', b''.join(lines[:120]))
        data = [l for l in lines if b' POSE ' in l or b' i ' in l or b' VELOCITY ' in l]
        put('libsurvive_fuzz', 'index_motion.rec', b''.join(lines[:10] + data[:150]))
        put('libsurvive_fuzz', 'index_motion.rec.gz', gzip.compress(b''.join(lines[:10] + data[:150]), mtime=0))
    cap = os.path.join(public, 'libsurvive-extras-data', 'tests', 'vive_cal.pcap.gz')
    if os.path.isfile(cap):
        with gzip.open(cap, 'rb') as f:
            pcap = f.read()
        linktype = struct.unpack_from('<I', pcap, 20)[0]
        pos, records, chunks, imu, light = 24, [], [], [], []
        while pos + 16 <= len(pcap):
            sec, usec, incl, orig = struct.unpack_from('<IIII', pcap, pos)
            rec_bytes = pcap[pos:pos + 16 + incl]
            d = pcap[pos + 16:pos + 16 + incl]
            pos += 16 + incl
            if len(d) < 64:
                continue
            typ, xfer, ep, dev = chr(d[8]), d[9], d[10], d[11]
            payload = d[64:]
            t_us = sec * 1000000 + usec
            if xfer == 2 and dev == 62:
                records.append(rec_bytes)
                if typ == 'C' and payload[:1] == b'\x11':
                    chunks.append(payload)
            elif xfer == 1 and dev == 62 and typ == 'C' and ep == 0x81 and payload[:1] == b'\x20':
                imu.append((t_us, payload, rec_bytes))
            elif xfer == 1 and dev == 62 and typ == 'C' and ep == 0x82:
                light.append(rec_bytes)
        # The readout ends at an empty chunk; its data is one zlib stream.
        readout = []
        for c in chunks:
            if len(c) >= 2 and c[1] == 0:
                break
            readout.append(c)
        if readout:
            put('vive_config_fuzz', 'vive_cal.chunks', b''.join(c[:64].ljust(64, b'\0') for c in readout))
            try:
                put('vive_config_fuzz', 'vive_cal.json', zlib.decompress(b''.join(c[2:2 + c[1]] for c in readout)))
            except zlib.error:
                pass
        for n, start in ((40, 0), (200, 0), (200, 10000)):
            seq, prev = b'', None
            for t_us, payload, _ in imu[start:start + n]:
                seq += vive_record(payload, 0 if prev is None else t_us - prev)
                prev = t_us
            put('vive_hid_fuzz', 'vive_cal_%d_%d' % (start, n), seq)
        # A small capture of the HMD: a GET_DESCRIPTOR exchange naming it (the capture started after
        # enumeration), its control traffic, some IMU and light reports.
        desc = bytes([18, 1, 0, 2, 0, 0, 0, 64]) + struct.pack('<HH', 0x28DE, 0x2000) + bytes(6)
        def usbmon(urb, typ, data, setup):
            h = struct.pack('<QBBBBHbbqiiII', urb, ord(typ), 2, 0x80, 62, 1, 0 if setup else ord('-'),
                            0 if data else ord('<'), 0, 0, 0, 18, len(data))
            return h + (bytes(setup) if setup else bytes(8)) + bytes(16) + data
        def record(payload):
            return struct.pack('<IIII', 1, 0, len(payload), len(payload)) + payload
        head = pcap[:24] + record(usbmon(7, 'S', b'', [0x80, 6, 0, 1, 0, 0, 18, 0])) + record(usbmon(7, 'C', desc, None))
        if linktype == 220:
            small_cap = head + b''.join(records[:150]) + b''.join(r for _, _, r in imu[:150]) + b''.join(light[:20])
            put('usbmon_fuzz', 'vive_cal_small.pcap', small_cap)
            put('usbmon_fuzz', 'vive_cal_small.pcap.gz', gzip.compress(small_cap, mtime=0))
            put('usbmon_fuzz', 'vive_cal_config.pcap', head + b''.join(records))

# Seeds for the HID target from the hand-made test capture too.
put('vive_hid_fuzz', 'synthetic', b''.join(vive_record(bytes([0x20]) + b''.join(
    struct.pack('<hhhhhhIB', 0, -8192, 0, 10, 0, 0, (1000 + 48000 * (i + k)) & 0xFFFFFFFF, (10 + i + k) & 0xFF)
    for k in range(3)), 1000) for i in range(8)))

# OBJ meshes: a cube with normals and texture coordinates, polygons to triangulate, negative
# (relative) indices, and a few malformed lines.
cube = b"""# cube
v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1
vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1
vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0
f 1/1/1 4/4/1 3/3/1 2/2/1\nf 5/1/2 6/2/2 7/3/2 8/4/2\nf 1/1/3 2/2/3 6/3/3 5/4/3
f 4/1/4 8/2/4 7/3/4 3/4/4\nf 1/1/5 5/2/5 8/3/5 4/4/5\nf 2/1/6 3/2/6 7/3/6 6/4/6
"""
put('obj_fuzz', 'cube.obj', cube)
put('obj_fuzz', 'triangle.obj', b'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n')
put('obj_fuzz', 'relative.obj', b'v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\ng part\nusemtl none\ns 1\n')
put('obj_fuzz', 'bad_index.obj', b'v 0 0 0\nv 1 0 0\nf 1 2 3\n')
put('obj_fuzz', 'nan.obj', b'v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n')
copy('obj_fuzz', os.path.join(src, 'tests', 'data', '**', '*.obj'))

for t in TARGETS:
    print('%-22s %3d seeds' % (t, count[t]))
