"""Writes a results file in the layout `hopper study` gives (configurations, scene labels, result
rows) from plain tuples, for the tools' tests:
  configurations: (index, orifice_diameter, cone_angle, particles, clog_window, time_limit, diameter)
  rows: (configuration, seed, replica, avalanche_size, clog_time, censored, end_reason), or with
        discharge_time and rest_avalanche_size after them (ROW_WITH_RULE)
"""
import h5py
import numpy as np

CONFIGURATION = np.dtype([("index", "i4"), ("orifice_diameter", "f8"), ("cone_angle", "f8"),
                          ("particles", "i8"), ("clog_window", "f8"), ("time_limit", "f8"),
                          ("diameter", "f8")])
ROW = np.dtype([("configuration", "i4"), ("seed", "u8"), ("replica", "i8"),
                ("avalanche_size", "i8"), ("clog_time", "f8"), ("censored", "u1"),
                ("end_reason", "i4")])
ROW_WITH_RULE = np.dtype(ROW.descr + [("discharge_time", "f8"), ("rest_avalanche_size", "i8")])


def write(path, configurations, rows, label):
    """`label(configuration tuple)` names each configuration's scene."""
    with h5py.File(path, "w") as f:
        f.attrs["study_text"] = "synthetic"
        f["configurations"] = np.array(configurations, dtype=CONFIGURATION)
        for c in configurations:
            f.create_group(f"scenes/{c[0]}").attrs["label"] = label(c)
        f["results"] = np.array(rows, dtype=ROW if not rows or len(rows[0]) == 7 else ROW_WITH_RULE)
