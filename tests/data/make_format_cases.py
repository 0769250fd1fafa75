#!/usr/bin/env python3
"""Writes the binary bad-input files of tests/data/bad/ for `radarcal import`
(SAPIENT, ASTERIX CAT048, pcap) and the good ASTERIX companions in
tests/data/good/, and prints their cases.tsv lines. Run once from the
repository root after changing a case; the files are committed.

The bytes are built field by field here (protobuf wire format by hand, CAT048
and pcap by their specifications), independently of the C++ code under test.
"""
import math
import os
import struct
import sys

BAD = "tests/data/bad"
GOOD = "tests/data/good"
NODE = "0b9d6b8e-4c1f-4f7a-9c39-2f1d3e5a7b01"


# --- protobuf wire format ---------------------------------------------------
def varint(v):
    out = b""
    while True:
        b = v & 0x7F
        v >>= 7
        if v:
            out += bytes([b | 0x80])
        else:
            return out + bytes([b])


def key(field, wire):
    return varint(field << 3 | wire)


def f_varint(field, v):
    return key(field, 0) + varint(v)


def f_double(field, v):
    return key(field, 1) + struct.pack("<d", v)


def f_bytes(field, b):
    if isinstance(b, str):
        b = b.encode()
    return key(field, 2) + varint(len(b)) + b


def timestamp(seconds, nanos=0):
    return f_bytes(1, f_varint(1, seconds) + (f_varint(2, nanos) if nanos else b""))


def message(content_field, content, seconds=1717243200, nanos=0, node=NODE):
    return timestamp(seconds, nanos) + f_bytes(2, node) + f_bytes(content_field, content)


def location(x, y, z=None, cs=1, datum=1, zone=None):
    b = f_double(1, x) + f_double(2, y)
    if z is not None:
        b += f_double(3, z)
    b += f_varint(7, cs) + f_varint(8, datum)
    if zone:
        b += f_bytes(9, zone)
    return b


def status(loc):
    return message(6, f_bytes(1, "01HZ9TQGG00000000000000001") + f_bytes(7, loc),
                   seconds=1717243200)


def detection(rng, az, cs=1, datum=1, seconds=1717243201, el=None,
              object_id="01HZ9TQGG00000000000000003"):
    rb = b""
    if el is not None:
        rb += f_double(1, el)
    rb += f_double(2, az) + f_double(3, rng) + f_varint(7, cs) + f_varint(8, datum)
    body = (f_bytes(1, "01HZ9TQGG00000000000000002") +
            f_bytes(2, object_id) + f_bytes(5, rb))
    return message(7, body, seconds=seconds)


def prefix32(msgs):
    return b"".join(struct.pack("<I", len(m)) + m for m in msgs)


def delimited(msgs):
    return b"".join(varint(len(m)) + m for m in msgs)


GOOD_STATUS = status(location(18.6466, 54.3520, 2.0))


# --- ASTERIX CAT048 ---------------------------------------------------------
def fspec(frns):
    n = (max(frns) - 1) // 7 + 1
    octets = [0] * n
    for frn in frns:
        octets[(frn - 1) // 7] |= 1 << (7 - (frn - 1) % 7)
    for i in range(n - 1):
        octets[i] |= 1
    return bytes(octets)


def record(sac, sic, tod_s, rho_m, theta_deg, track=None):
    frns = [1, 2, 4] + ([11] if track is not None else [])
    b = fspec(frns) + bytes([sac, sic])
    t = round(tod_s * 128)
    b += bytes([t >> 16 & 0xFF, t >> 8 & 0xFF, t & 0xFF])
    b += struct.pack(">HH", round(rho_m * 256 / 1852.0), round(theta_deg * 65536 / 360.0) % 65536)
    if track is not None:
        b += struct.pack(">H", track)
    return b


def block(cat, body):
    return bytes([cat]) + struct.pack(">H", len(body) + 3) + body


# --- pcap -------------------------------------------------------------------
def ethernet_udp(payload, port=8600):
    udp = struct.pack(">HHHH", port, port, 8 + len(payload), 0) + payload
    ip = struct.pack(">BBHHHBBH4s4s", 0x45, 0, 20 + len(udp), 0, 0x4000, 64, 17, 0,
                     bytes([10, 0, 0, 1]), bytes([10, 0, 0, 2]))
    return b"\x02\x00\x00\x00\x00\x02\x02\x00\x00\x00\x00\x01\x08\x00" + ip + udp


def pcap(frames, big_endian=False, nanos=False, link=1):
    e = ">" if big_endian else "<"
    magic = 0xA1B23C4D if nanos else 0xA1B2C3D4
    out = struct.pack(e + "IHHiIII", magic, 2, 4, 0, 0, 65535, link)
    for i, frame in enumerate(frames):
        out += struct.pack(e + "IIII", 1717243200 + i, 0, len(frame), len(frame)) + frame
    return out


CASES = []


def bad(name, data, args, expected):
    path = os.path.join(BAD, name)
    with open(path, "wb") as f:
        f.write(data)
    CASES.append((name.split(".")[0], args.replace("FILE", "{bad}/" + name),
                  "{bad}/" + name + ":" + expected))


def main():
    sap = "import --format=sapient --input=FILE --output_dir={out}/imp"
    ast = ("import --format=asterix048 --input=FILE "
           "--network={good}/network_asterix.json --output_dir={out}/imp")
    one = prefix32([GOOD_STATUS])
    bad("sapient_empty.sapient", b"", sap, "0: empty file")
    bad("sapient_prefix_4gb.sapient", b"\xff\xff\xff\xff" + b"\x0a\x00",
        sap + " --sapient_framing=prefix32le",
        "0: frame length 4294967295 exceeds the limit of 67108864 bytes")
    bad("sapient_truncated_frame.sapient", one + struct.pack("<I", 200) + b"x" * 10,
        sap + " --sapient_framing=prefix32le",
        "%d: frame of 200 bytes runs past the end (10 bytes left)" % len(one))
    bad("sapient_truncated_prefix.sapient", one + b"\x10\x00",
        sap + " --sapient_framing=prefix32le",
        "%d: truncated length prefix: 2 of 4 bytes left" % len(one))
    bad("sapient_varint_truncated.sapient", delimited([GOOD_STATUS]) + b"\x80",
        sap + " --sapient_framing=varint",
        "%d: truncated varint length prefix" % len(delimited([GOOD_STATUS])))
    bad("sapient_not_sapient.sapient", b"time_s,radar_id,range_m,azimuth_deg\n1,R1,2,3\n",
        sap, "0: not a SAPIENT stream")
    bad("sapient_bad_protobuf.sapient", prefix32([b"\xff\xff\xff\xff\xff\xff"]),
        sap + " --sapient_framing=prefix32le",
        "0: message 0: does not parse as a SapientMessage")
    bad("sapient_no_timestamp.sapient", prefix32([f_bytes(2, NODE)]),
        sap + " --sapient_framing=prefix32le", "0: message 0: no timestamp")
    bad("sapient_timestamp_out_of_range.sapient",
        prefix32([message(6, b"", nanos=2000000000)]), sap,
        "0: message 0: timestamp out of range")
    det = detection(1000.0, 45.0)
    bad("sapient_detection_before_location.sapient", prefix32([det]), sap,
        "0: message 0: detection of node %s before any StatusReport.node_location" % NODE)
    bad("sapient_nan_range.sapient", prefix32([GOOD_STATUS, detection(float("nan"), 45.0)]),
        sap, "%d: message 1: range_bearing holds a non-finite value" % len(one))
    bad("sapient_infinite_latitude.sapient",
        prefix32([status(location(18.6, float("inf"), 2.0))]), sap + " --sapient_framing=prefix32le",
        "0: message 0: node_location: location x, y or z is not finite")
    bad("sapient_unknown_units.sapient", prefix32([GOOD_STATUS, detection(1000.0, 45.0, cs=0)]),
        sap, "%d: message 1: range_bearing coordinate_system 0 is not one of 1-4" % len(one))
    bad("sapient_utm_without_zone.sapient",
        prefix32([status(location(500000.0, 6000000.0, 2.0, cs=5))]),
        sap + " --sapient_framing=prefix32le",
        "0: message 0: node_location: UTM location without utm_zone")
    bad("sapient_negative_range.sapient", prefix32([GOOD_STATUS, detection(-5.0, 45.0)]),
        sap, "%d: message 1: range_bearing.range must be at least 1 mm" % len(one))
    # Found fuzzing (issue 19): each was imported into a measurements.csv that
    # calibrate refuses (a range written as 0.000000, beyond 1,000 km, a span
    # over 366 days).
    bad("sapient_range_below_1mm.sapient", prefix32([GOOD_STATUS, detection(1e-7, 45.0)]),
        sap, "%d: message 1: range_bearing.range must be at least 1 mm" % len(one))
    bad("sapient_range_beyond_limit.sapient",
        prefix32([GOOD_STATUS, detection(2000.0, 45.0, cs=3)]), sap,
        "%d: message 1: range beyond 1,000 km" % len(one))
    bad("sapient_span_400_days.sapient",
        prefix32([GOOD_STATUS, detection(1000.0, 45.0),
                  detection(1000.0, 45.0, seconds=1717243201 + 400 * 86400)]), sap,
        "0: the detections span 400.0 days, and one log may span at most 366 days")
    two = prefix32([GOOD_STATUS, detection(1000.0, 45.0)])
    bad("sapient_datum_change.sapient",
        two + prefix32([detection(1000.0, 46.0, datum=2, seconds=1717243202)]), sap,
        "%d: message 2: node %s changes its north datum from 'true' to 'magnetic'" % (len(two), NODE))
    bad("sapient_elevation_out_of_range.sapient",
        prefix32([GOOD_STATUS, detection(1000.0, 45.0, el=95.0)]), sap,
        "%d: message 1: range_bearing.elevation beyond +-90 degrees" % len(one))

    bad("sapient_object_id_comma.sapient",
        prefix32([GOOD_STATUS, detection(1000.0, 45.0, object_id="T1,T2")]), sap,
        "%d: message 1: object_id holds a space, comma, quote" % len(one))
    bad("sapient_node_id_not_ascii.sapient",
        prefix32([
            message(6, f_bytes(7, location(18.6466, 54.3520, 2.0)),
                          node="n\xc3\x28")]), sap + " --sapient_framing=prefix32le",
        "0: message 0: node_id holds a space, comma, quote")

    good_block = block(48, record(25, 1, 43200.0, 1000.0, 45.0, 7))
    bad("asterix_unknown_category.ast", good_block + block(62, b"\x80\x19\x01"), ast,
        "%d: unknown ASTERIX category 62" % len(good_block))
    bad("asterix_len_too_small.ast", b"\x30\x00\x02", ast,
        "0: data block LEN 2 is smaller than its 3-octet header")
    bad("asterix_len_past_end.ast", b"\x30\x00\x40" + b"\x00" * 10, ast,
        "0: data block LEN 64 runs past the end (13 octets left)")
    bad("asterix_truncated_header.ast", good_block + b"\x30\x00", ast,
        "%d: truncated data block header: 2 of 3 octets" % len(good_block))
    bad("asterix_fspec_too_long.ast", block(48, b"\x81\x01\x01\x01\x01\x19\x01"), ast,
        "3: wrong FSPEC: longer than the 4 octets of CAT048's 28 items")
    bad("asterix_empty_fspec.ast", block(48, b"\x00\x19\x01"), ast,
        "3: wrong FSPEC: no item present")
    bad("asterix_fspec_past_block.ast", block(48, b"\x01"), ast,
        "3: FSPEC runs past the end of its data block")
    bad("asterix_item_past_block.ast", block(48, b"\xF0\x19\x01\x00\x00\x01\x20\x01\x00"), ast,
        "3: I048/040 runs past the end of its data block")
    bad("asterix_repetitive_past_end.ast",
        block(48, fspec([1, 10]) + b"\x19\x01\x05" + b"\x00" * 8), ast,
        "3: I048/250 runs past the end of its data block")
    bad("asterix_sp_zero_length.ast", block(48, fspec([1, 27]) + b"\x19\x01\x00"), ast,
        "3: SP has length 0 (it counts itself)")
    bad("asterix_time_of_day_over_24h.ast",
        block(48, fspec([1, 2, 4]) + b"\x19\x01\xff\xff\xff\x01\x00\x20\x00"), ast,
        "3: I048/140 time of day 16777215/128 s is not below 24 h")
    bad("asterix_only_service_messages.ast", block(34, b"\xC0\x19\x01\x02"), ast,
        "0: no detections kept")
    bad("pcap_truncated_header.pcap", pcap([])[:14], ast,
        "0: truncated pcap header: 14 of 24 bytes")
    bad("pcap_bad_link_type.pcap", pcap([ethernet_udp(good_block)], link=147), ast,
        "20: pcap link type 147 is not Ethernet")
    frame = ethernet_udp(good_block)
    bad("pcap_packet_past_end.pcap", pcap([frame])[:-5], ast,
        "24: pcap packet of %d bytes runs past the end (%d bytes left)" % (len(frame), len(frame) - 5))
    # Big-endian, nanosecond capture whose second datagram holds category 1.
    frames = [ethernet_udp(good_block), ethernet_udp(block(1, b"\x80\x19\x01"))]
    data = pcap(frames, big_endian=True, nanos=True)
    offset = 24 + 16 + len(frames[0]) + 16 + 14 + 20 + 8
    bad("pcap_big_endian_unknown_category.pcap", data, ast,
        "%d: unknown ASTERIX category 1" % offset)

    # Good companions: a little ASTERIX log of two radars, raw, for the
    # network_asterix.json above.
    blocks = b""
    for i in range(40):
        blocks += block(48, record(25, 1, 43200.0 + i, 1000.0 + i, 45.0, 7))
        blocks += block(48, record(25, 2, 43200.5 + i, 1200.0 - i, 300.0, 9))
    with open(os.path.join(GOOD, "flight_asterix.ast"), "wb") as f:
        f.write(blocks)
    for name, args, expected in CASES:
        print("%s\t%s\t2\t%s" % (name, args, expected))


if __name__ == "__main__":
    main()
