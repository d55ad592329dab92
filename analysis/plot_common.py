"""Helpers shared by the analysis/ plot scripts: read swc's CSV and JSON outputs, set up Agg.

swc's CSV files (apps/swc, io layer) start with '#' provenance comment lines, then one header
row, then data rows. Numeric columns come back as float numpy arrays, the others (e.g. the event
`kind`) as numpy arrays of str. Run with Debian's /usr/bin/python3 (python3-matplotlib, -numpy).
"""

import csv
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")  # no display: files only

import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)
import numpy as np  # noqa: E402


class Table:
    """Columns of one CSV file by name, plus its '#' comment lines (without the '#')."""

    def __init__(self, path, columns, comments):
        self.path = path
        self.columns = columns
        self.comments = comments

    def __getitem__(self, name):
        if name not in self.columns:
            raise KeyError(f"{self.path}: no column '{name}' (columns: {', '.join(self.columns)})")
        return self.columns[name]

    def __contains__(self, name):
        return name in self.columns

    def __len__(self):
        return len(next(iter(self.columns.values()))) if self.columns else 0


def fail(message):
    """Print message to stderr and exit 1."""
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(1)


def read_csv(path):
    """Read an swc CSV file. Raises SystemExit with a message naming the file on any problem."""
    if not os.path.isfile(path):
        fail(f"{path}: no such file")
    comments, rows, header = [], [], None
    with open(path, newline="") as f:
        for lineno, line in enumerate(f, 1):
            if line.startswith("#"):
                comments.append(line[1:].strip())
                continue
            if not line.strip():
                continue
            fields = next(csv.reader([line]))
            if header is None:
                header = [h.strip() for h in fields]
                continue
            if len(fields) != len(header):
                fail(f"{path}:{lineno}: {len(fields)} fields, header has {len(header)}")
            rows.append(fields)
    if header is None:
        fail(f"{path}: no header row")
    columns = {}
    for j, name in enumerate(header):
        raw = [r[j].strip() for r in rows]
        try:
            columns[name] = np.array([float(v) for v in raw], dtype=float)
        except ValueError:
            columns[name] = np.array(raw, dtype=str)
    return Table(path, columns, comments)


def read_json(path):
    """Read a JSON file, or return None if it does not exist."""
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return json.load(f)


def find_key(obj, key):
    """The first value stored under `key` anywhere in nested dicts/lists, or None."""
    if isinstance(obj, dict):
        if key in obj:
            return obj[key]
        obj = list(obj.values())
    if isinstance(obj, list):
        for v in obj:
            r = find_key(v, key)
            if r is not None:
                return r
    return None


def comment_value(table, key):
    """A number given as `key=VALUE` or `key: VALUE` (or `--key VALUE`) in the '#' comments."""
    pattern = re.compile(r"(?:^|[\s,{\"'-])" + re.escape(key) + r"[\"']?\s*[=: ]\s*([-+0-9.eE]+)")
    for line in table.comments:
        m = pattern.search(line)
        if m:
            try:
                return float(m.group(1))
            except ValueError:
                pass
    return None


def savefig(fig, path):
    """Write a PNG atomically (temp file + rename) and report it."""
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, path)
    plt.close(fig)
    print(f"wrote {path}")
