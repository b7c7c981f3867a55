#!/usr/bin/env python3
"""Writes the small hand-made captures in this folder (run from here; the outputs are committed).

Each file exercises one path of tracking/usbmon_capture.cpp; see README.md."""
import gzip
import struct


def pcap_header(linktype):
    return struct.pack('<IHHiIII', 0xA1B2C3D4, 2, 4, 0, 0, 65535, linktype)


def usbmon(urb, typ, xfer, ep, dev, bus, sec, usec, status, length, data, setup=None, mmapped=True):
    h = struct.pack('<QBBBBHbbqiiII', urb, ord(typ), xfer, ep, dev, bus, 0 if setup else ord('-'),
                    0 if data else ord('<'), sec, usec, status, length, len(data))
    h += bytes(setup) if setup else bytes(8)
    if mmapped:
        h += struct.pack('<iiII', 0, 0, 0, 0)
    return h + data


def record(payload, sec, usec, caplen=None):
    return struct.pack('<IIII', sec, usec, len(payload) if caplen is None else caplen, len(payload)) + payload


def vive_report(seq0, tick0):
    r = bytes([0x20])
    for k in range(3):
        seq = (seq0 + k) & 0xFF
        r += struct.pack('<hhhhhhIB', 0, -8192, 0, 10, 0, 0, (tick0 + 48000 * k) & 0xFFFFFFFF, seq)
    return r


def good_packets(mmapped):
    # GET_DESCRIPTOR(device) for 28de:2000 on bus 3 device 7, then three IMU reports, then a disconnect.
    desc = bytes([18, 1, 0, 2, 0, 0, 0, 64]) + struct.pack('<HH', 0x28DE, 0x2000) + bytes(6)
    p = [usbmon(1, 'S', 2, 0x80, 7, 3, 100, 0, -115, 18, b'', [0x80, 6, 0, 1, 0, 0, 18, 0], mmapped),
         usbmon(1, 'C', 2, 0x80, 7, 3, 100, 10, 0, 18, desc, None, mmapped)]
    for i in range(3):
        rep = vive_report(10 + i, 1000 + 48000 * i)
        p.append(usbmon(10 + i, 'C', 1, 0x81, 7, 3, 101, 1000 * i, 0, 52, rep, None, mmapped))
    p.append(usbmon(20, 'C', 1, 0x81, 7, 3, 101, 5000, -108, 0, b'', None, mmapped))
    return p


def write(name, data):
    with open(name, 'wb') as f:
        f.write(data)


good220 = pcap_header(220) + b''.join(record(p, 100, i) for i, p in enumerate(good_packets(True)))
good189 = pcap_header(189) + b''.join(record(p, 100, i) for i, p in enumerate(good_packets(False)))
write('vive_unplugged_220.pcap', good220)
write('vive_unplugged_189.pcap', good189)
write('not_a_pcap.pcap', b'this is a text file, not a packet capture\n')
write('wrong_linktype.pcap', pcap_header(1) + record(bytes(60), 1, 0))
write('truncated.pcap', good220[:len(good220) - 30])
write('short_record.pcap', pcap_header(220) + record(bytes(30), 1, 0))
over = bytearray(good_packets(True)[2])
struct.pack_into('<I', over, 36, 200)  # len_cap beyond the record
write('data_overrun.pcap', pcap_header(220) + record(bytes(over), 1, 0))
write('bad_gzip.pcap.gz', b'\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03' + b'garbage, not deflate data' * 4)
write('truncated.pcap.gz', gzip.compress(good220)[:60])

# A capture with faults a recording must count, not drop silently: a completion with status -32
# (-EPIPE, a stall), an empty completion, and a report whose ID byte is 0x21 instead of 0x20.
def faulty_packets():
    p = good_packets(True)[:3]  # descriptor and the first IMU report
    p.append(usbmon(30, 'C', 1, 0x81, 7, 3, 101, 1500, -32, 0, b'', None, True))
    p.append(usbmon(31, 'C', 1, 0x81, 7, 3, 101, 1600, 0, 0, b'', None, True))
    bad = bytearray(vive_report(11, 1000 + 48000))
    bad[0] = 0x21
    p.append(usbmon(32, 'C', 1, 0x81, 7, 3, 101, 2000, 0, 52, bytes(bad), None, True))
    p.append(usbmon(33, 'C', 1, 0x81, 7, 3, 101, 3000, 0, 52, vive_report(12, 1000 + 96000), None, True))
    return p


write('vive_faults.pcap', pcap_header(220) + b''.join(record(p, 100, i) for i, p in enumerate(faulty_packets())))
