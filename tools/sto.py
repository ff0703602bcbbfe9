"""Read OpenSim .sto/.mot files (header up to 'endheader', then labels and rows).

Used by kneesim's plotting scripts; importable from any Python with numpy:
    from sto import read_sto
    t = read_sto("laxity_ap.sto")   # -> dict: 'name', 'in_degrees', 'labels', 'data' (rows x cols)
"""
import numpy as np


def read_sto(path):
    with open(path) as f:
        lines = f.read().splitlines()
    try:
        end = lines.index("endheader")
    except ValueError:
        raise SystemExit(f"{path}: no 'endheader' line (not an OpenSim .sto/.mot file)")
    header = lines[:end]
    in_degrees = any(l.startswith("inDegrees") and "yes" in l for l in header)
    labels = lines[end + 1].split()
    rows = [l.split() for l in lines[end + 2:] if l.strip()]
    data = np.array(rows, dtype=float) if rows else np.zeros((0, len(labels)))
    return {"name": header[0] if header else "", "in_degrees": in_degrees,
            "labels": labels, "data": data}


def column(table, label):
    try:
        return table["data"][:, table["labels"].index(label)]
    except ValueError:
        raise SystemExit(f"no column '{label}' (have: {', '.join(table['labels'])})")
