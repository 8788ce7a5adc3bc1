#!/usr/bin/python3
"""Compares the tables of two directories: every .csv and .md of NEW
against the file of the same name in REF. CSV: every value (as a number
where both are numbers; the column names under the suite's names, so a
table with the old names compares with its re-written one); markdown: the
body rows of its tables (the headers may name the columns differently).
Prints one line per file (same numbers / DIFFERS with the differences /
new / not rebuilt); exit status 1 when any table differs.

Usage: compare_tables.py NEW REF"""
import sys

from granularpost import csvio


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2 or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    bad, lines = csvio.compare_dirs(argv[0], argv[1])
    print("\n".join(lines))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
