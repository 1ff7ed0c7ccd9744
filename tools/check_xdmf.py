#!/usr/bin/python3
"""Check that an XDMF sidecar written by hopper is well-formed and that every HDF DataItem it
names exists in the HDF5 file with the dimensions it states (what ParaView's reader needs).

usage: tools/check_xdmf.py FILE.xmf
"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py


def check(path):
    root = ET.parse(path).getroot()
    assert root.tag == "Xdmf", "root element is not Xdmf"
    base = os.path.dirname(os.path.abspath(path))
    grids = root.findall("./Domain/Grid/Grid")
    assert grids, "no time steps"
    times = []
    for grid in grids:
        times.append(float(grid.find("Time").get("Value")))
        count = int(grid.find("Topology").get("NumberOfElements"))
        assert grid.find("Topology").get("TopologyType") == "Polyvertex"
        for item in grid.iter("DataItem"):
            file_name, dataset = item.text.strip().split(":", 1)
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            assert dims[0] == count, f"{dataset}: {dims[0]} rows for {count} points"
            with h5py.File(os.path.join(base, file_name), "r") as f:
                assert dataset in f, f"{dataset} missing in {file_name}"
                assert f[dataset].shape == dims, f"{dataset}: shape {f[dataset].shape} != {dims}"
    assert times == sorted(times), "time steps out of order"
    print(f"{path}: {len(grids)} time steps, all datasets present")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    check(sys.argv[1])
