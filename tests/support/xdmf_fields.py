"""Checks an XDMF file against its HDF5 data and lists its fields.

usage: /usr/bin/python3 xdmf_fields.py FILE.xdmf
Parses the XML, opens every HDF DataItem's dataset (h5py) and compares its shape with the
item's Dimensions; prints one line "grid attribute center" per distinct attribute of each
top-level grid. Exits non-zero with a message on the first mismatch.
"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py


def main(path):
    root = ET.parse(path).getroot()
    if root.tag != "Xdmf":
        sys.exit(f"{path}: root element is {root.tag}, not Xdmf")
    here = os.path.dirname(os.path.abspath(path))
    files = {}
    for item in root.iter("DataItem"):
        if item.get("Format") != "HDF":
            continue
        name, dataset = item.text.strip().split(":", 1)
        if name not in files:
            files[name] = h5py.File(os.path.join(here, name), "r")
        if dataset not in files[name]:
            sys.exit(f"{path}: {name}:{dataset} does not exist")
        dims = tuple(int(d) for d in item.get("Dimensions").split())
        shape = files[name][dataset].shape
        if shape != dims:
            sys.exit(f"{path}: {name}:{dataset} has shape {shape}, the XDMF says {dims}")
    seen = set()
    for grid in root.find("Domain").findall("Grid"):
        for attr in grid.iter("Attribute"):
            key = (grid.get("Name"), attr.get("Name"), attr.get("Center"))
            if key not in seen:
                seen.add(key)
                print(*key)


if __name__ == "__main__":
    main(sys.argv[1])
