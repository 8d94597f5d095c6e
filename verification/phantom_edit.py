#!/usr/bin/env python3
"""Writes a copy of a Phantom native dump with one value replaced, to test how a reader takes a
bad value another code wrote. A dump is a sequence of Fortran records (4-byte length, data,
4-byte length); a record of 16-character tags is followed by one record of their values: one
value per tag in a header block, one per particle (a single tag) in an array block.
Usage: phantom_edit.py DUMP OUT TAG OCCURRENCE INDEX VALUE
  OCCURRENCE counts repeats of TAG from 1 (Phantom repeats dustfrac once per species), INDEX is
  the particle from 1 in an array and ignored in a header block."""
import struct
import sys

source, out, tag, occurrence, index, value = sys.argv[1:7]
occurrence, index, value = int(occurrence), int(index), float(value)
data = bytearray(open(source, "rb").read())
records, at = [], 0
while at + 4 <= len(data):
    length = struct.unpack_from("<i", data, at)[0]
    records.append((at + 4, length))
    at += length + 8


def tags_of(offset, length):
    raw = bytes(data[offset:offset + length])
    if length == 0 or length % 16 or not all(32 <= c < 127 for c in raw):
        return None
    return [raw[i:i + 16].decode().strip() for i in range(0, length, 16)]


particles, seen = None, 0
for k in range(len(records) - 1):
    tags = tags_of(*records[k])
    if not tags:
        continue
    offset, length = records[k + 1]
    if "nparttot" in tags and particles is None:  # the first header block: 4- or 8-byte ints
        size = length // len(tags)
        particles = int.from_bytes(data[offset + size * tags.index("nparttot"):][:size], "little")
    if tag not in tags:
        continue
    seen += 1
    if seen != occurrence:
        continue
    if len(tags) > 1:  # a header block: one value per tag
        size, position = length // len(tags), tags.index(tag)
    else:  # an array: one value per particle
        size, position = length // particles, index - 1
    fmt = {8: "<d", 4: "<f"}.get(size)
    if fmt is None:
        sys.exit(f"{source}: '{tag}' has {size}-byte values, not a real")
    struct.pack_into(fmt, data, offset + size * position, value)
    open(out, "wb").write(data)
    sys.exit(0)
sys.exit(f"{source}: no occurrence {occurrence} of '{tag}'")
