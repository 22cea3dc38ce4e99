"""tests/fuzz/flm_crc.py - CRC-32C of flexloads matrix files (docs/format.md sections 3 and 4), for the test
scripts that make damaged or altered files, and to turn an input of the upstream fuzz targets back into files:

    /usr/bin/python3 tests/fuzz/flm_crc.py INPUT PREFIX   # PREFIX.0.flm [PREFIX.1.flm], checksums recomputed

(INPUT: a control byte and one or two matrix files, the second starting at the next magic number, as
fuzz_upstream_files in tests/fuzz/fuzz_common.h reads it).
"""
import struct
import sys

MAGIC = bytes([0x89, ord('F'), ord('L'), ord('M'), 13, 10, 0x1a, 10])


def crc32c(data):
    crc = 0xFFFFFFFF
    for x in data:
        crc ^= x
        for _ in range(8):
            crc = (crc >> 1) ^ (0x82F63B78 if crc & 1 else 0)
    return crc ^ 0xFFFFFFFF


def fix_crcs(b):
    """Recompute the preamble's and every record's checksum of the file image b (a bytearray) in place."""
    if len(b) < 20:
        return b
    b[16:20] = struct.pack('<I', crc32c(b[:16]))
    pos = 20
    while len(b) - pos >= 16:
        n = 12 + struct.unpack('<Q', b[pos + 4:pos + 12])[0]
        if n + 4 > len(b) - pos:
            break
        b[pos + n:pos + n + 4] = struct.pack('<I', crc32c(b[pos:pos + n]))
        pos += n + 4
    return b


if __name__ == '__main__':
    data = bytearray(open(sys.argv[1], 'rb').read())[1:]
    i = data.find(MAGIC, 1)
    for k, f in enumerate([data] if i < 0 else [data[:i], data[i:]]):
        open('%s.%d.flm' % (sys.argv[2], k), 'wb').write(fix_crcs(bytearray(f)))
