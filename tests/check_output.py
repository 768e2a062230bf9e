#!/usr/bin/env python3
"""Strict checks of what cylstab prints, for tests/test_cli_convention.c.

  check_output.py csv FILE...   each FILE is a CSV as the verbs write it
  check_output.py json FILE     FILE holds exactly one JSON value

CSV (read with Python's csv module, strict=True): a header line of unique,
non-empty names, then rows; no comment ('#') or blank lines; every row has
the header's field count; a field of a numeric column (every column but
the names in TEXT_COLUMNS or ending in _mode) is a number that parses
('nan' and 'inf' allowed) and is printed in the shortest form that reads
back to the same double (as many significant digits as Python's repr,
which is the shortest round-trip form).

JSON: one value and nothing after it (whitespace aside); NaN and Infinity
refused (not JSON); every number literal the shortest round-trip form.

Exit status 0 when everything holds, 1 with one line per problem on
stderr otherwise (at most 20), 2 on bad usage.
"""
import csv
import json
import re
import sys

TEXT_COLUMNS = {"sweep", "regime", "floquet_note", "note", "criticality",
                "mode", "label"}
NUMBER = re.compile(r"^-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
problems = []


def problem(msg):
    problems.append(msg)


def sig_digits(text):
    """Significant digits of a decimal literal."""
    mant = re.split("[eE]", text.lstrip("+-"))[0].replace(".", "")
    mant = mant.lstrip("0").rstrip("0")
    return max(len(mant), 1)


def check_number(text, where):
    if text in ("nan", "inf", "-inf"):
        return
    if not NUMBER.match(text):
        problem("%s: '%s' is not a number" % (where, text))
        return
    value = float(text)
    if float(repr(value)) != value:  # cannot happen; keeps the check honest
        problem("%s: '%s' does not read back" % (where, text))
    shortest = sig_digits(repr(value))
    if sig_digits(text) > shortest:
        problem("%s: '%s' has %d significant digits, the shortest form that "
                "reads back (%s) has %d" % (where, text, sig_digits(text),
                                            repr(value), shortest))


def is_text_column(name):
    return name in TEXT_COLUMNS or name.endswith("_mode")


def check_csv(path):
    with open(path, newline="") as f:
        data = f.read()
    if not data.endswith("\n"):
        problem("%s: no newline at the end" % path)
    for i, line in enumerate(data.split("\n")[:-1], 1):
        if line.startswith("#"):
            problem("%s:%d: a comment line" % (path, i))
        if line.strip() == "":
            problem("%s:%d: a blank line" % (path, i))
    reader = csv.reader(data.splitlines(), strict=True)
    try:
        rows = list(reader)
    except csv.Error as e:
        problem("%s: not strict CSV: %s" % (path, e))
        return
    if not rows:
        problem("%s: empty (no header)" % path)
        return
    header = rows[0]
    if len(set(header)) != len(header) or any(not h for h in header):
        problem("%s: header names empty or repeated: %s" % (path, header))
    if len(rows) < 2:
        problem("%s: a header and no rows" % path)
    for r, row in enumerate(rows[1:], 2):
        if len(row) != len(header):
            problem("%s:%d: %d fields, the header has %d" %
                    (path, r, len(row), len(header)))
            continue
        for name, field in zip(header, row):
            if not is_text_column(name):
                check_number(field, "%s:%d: column %s" % (path, r, name))
            elif "," in field or '"' in field:
                problem("%s:%d: column %s: '%s'" % (path, r, name, field))


def check_json(path):
    with open(path) as f:
        text = f.read()

    def no_constant(name):
        problem("%s: %s is not JSON" % (path, name))
        return float("nan")

    def number(lit):
        check_number(lit, path)
        return float(lit)

    try:
        value, end = json.JSONDecoder(
            parse_float=number, parse_int=number,
            parse_constant=no_constant).raw_decode(text.lstrip())
    except ValueError as e:
        problem("%s: not JSON: %s" % (path, e))
        return
    if text.lstrip()[end:].strip():
        problem("%s: more than one JSON value (or text after it)" % path)
    del value


def main(argv):
    if len(argv) < 3 or argv[1] not in ("csv", "json"):
        sys.stderr.write(__doc__)
        return 2
    for path in argv[2:]:
        (check_csv if argv[1] == "csv" else check_json)(path)
    for p in problems[:20]:
        sys.stderr.write(p + "\n")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
