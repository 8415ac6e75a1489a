#!/usr/bin/env python3
"""Crafted bad seeds for the fuzz corpora (the generated good ones come from fuzz_make_seeds).
Usage: tests/fuzz/make_bad_seeds.py tests/fuzz/corpus   (after fuzz_make_seeds wrote its files)"""
import struct
import sys
import zlib
from pathlib import Path


def png(width, height, colour_type, idat, bit_depth=8):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


def main(root):
    root = Path(root)
    y = root / "fuzz_yaml"
    (y / "bad_duplicate_key.yaml").write_text(
        "study: dup\ndrum:\n  radius_m: 0.015\n  radius_m: 0.05\n  length_m: 0.004\n")
    (y / "bad_two_documents.yaml").write_text("study: a\n---\nstudy: b\n")
    (y / "bad_aliases.yaml").write_text(
        "a: &a [x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a]\n"
        "c: &c [*b, *b, *b, *b, *b, *b, *b, *b]\nstudy: *c\n")
    (y / "bad_matrix.yaml").write_text(
        "study: m\nmatrix:\n  drum.paper_rpm: [1, 2, 3, 4, 5, 6, 7, 8]\n"
        "  fill.volume_ratio: [1, 1/3, 1/2, 2, 3, 1/4, 4, 5]\n  run.revolutions: [1, 2, 3, 1e300]\n")
    (y / "bad_types.yaml").write_text("study: [1, 2]\ndrum: 7\nrun: {frames_per_revolution: -3}\n")
    p = root / "fuzz_png"
    # libpng refuses each of these after the chunk walk and the CRCs pass (issue 17).
    (p / "bad_short_idat.png").write_bytes(png(2000, 2000, 0, zlib.compress(b"\0" * 1000)))
    (p / "bad_width.png").write_bytes(png(2**31 - 1, 1, 0, zlib.compress(b"\0" * 2)))
    (p / "bad_colour_type.png").write_bytes(png(4, 4, 5, zlib.compress(b"\0" * 20)))
    (p / "bad_huge.png").write_bytes(png(100000, 100000, 0, zlib.compress(b"\0" * 100)))
    j = root / "fuzz_jpeg"
    good = (j / "rgb_16x8.jpg").read_bytes()
    (j / "bad_truncated.jpg").write_bytes(good[: len(good) // 2])
    sof = good.find(b"\xff\xc0")
    huge = bytearray(good)
    huge[sof + 5:sof + 9] = struct.pack(">HH", 60000, 60000)  # height, width
    (j / "bad_huge.jpg").write_bytes(bytes(huge))
    r = root / "fuzz_runh5"
    run = (r / "tiny_run.h5").read_bytes()
    (r / "bad_truncated.h5").write_bytes(run[: len(run) // 2])
    (r / "bad_header_only.h5").write_bytes(run[:96])
    c = root / "fuzz_checkpoint"
    ck = (c / "stepped.ckpt").read_bytes()
    (c / "bad_truncated.ckpt").write_bytes(ck[: len(ck) // 2])
    (c / "bad_magic.ckpt").write_bytes(b"DSENGCK0" + ck[8:])
    bed = (c / "settled.bed").read_bytes()
    (c / "bad_truncated.bed").write_bytes(bed[: len(bed) - 100])
    jr = root / "fuzz_journal"
    journal = (jr / "3_frames.journal").read_bytes()
    record = len(journal) // 3  # 6 beads: a 48-byte header, 9 x 6 floats, an 8-byte checksum
    (jr / "bad_cut.journal").write_bytes(journal[: 2 * record + record // 2])
    flipped = bytearray(journal)
    flipped[record + 60] ^= 0x10  # frame 1, a position bit
    (jr / "bad_bit_flipped.journal").write_bytes(bytes(flipped))


if __name__ == "__main__":
    main(sys.argv[1])
