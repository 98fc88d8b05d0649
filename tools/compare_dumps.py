#!/usr/bin/env python3
"""Compares two dumps of `examples/jac_dump.rs` (or `dual4_dump.rs`) line by line as
numbers: counts the entries that differ only in the sign of a zero and those that
differ in value (with the largest relative difference).

    python3 tools/compare_dumps.py old.txt new.txt
"""
import re
import sys

NUM = re.compile(r"-?(?:\d+\.?\d*(?:e-?\d+)?|inf|NaN)")


def main(a_path: str, b_path: str) -> int:
    with open(a_path) as fa, open(b_path) as fb:
        a_lines, b_lines = fa.read().splitlines(), fb.read().splitlines()
    if len(a_lines) != len(b_lines):
        print(f"different line counts: {len(a_lines)} / {len(b_lines)}")
        return 2
    lines = zeros = values = 0
    worst = 0.0
    for la, lb in zip(a_lines, b_lines):
        if la == lb:
            continue
        lines += 1
        na, nb = NUM.findall(la), NUM.findall(lb)
        if len(na) != len(nb):
            print(f"different entries in line: {la[:40]}")
            return 2
        for x, y in zip(na, nb):
            if x == y:
                continue
            fx, fy = float(x), float(y)
            if fx == fy:
                zeros += 1
            else:
                values += 1
                worst = max(worst, abs(fx - fy) / max(abs(fx), abs(fy)))
    print(f"{lines} lines differ: {zeros} entries by the sign of a zero, "
          f"{values} in value (largest relative difference {worst:.3e})")
    return 1 if values else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
