# SPDX-License-Identifier: MIT
"""Reads the VTK XML files rollsim writes, with xml.etree and numpy alone (no VTK): a .vts
StructuredGrid whose Float64 arrays lie in one raw appended block (UInt64 byte counts,
little-endian), and a .pvd collection. Each reader asserts the layout a VTK reader relies on.
The CLI tests check the files with it; the plotting scripts read them with it."""
import xml.etree.ElementTree as ET

import numpy as np

APPENDED = b'<AppendedData encoding="raw">'
TRAILER = b"\n  </AppendedData>\n</VTKFile>\n"


def read_vts(path):
    """{"dims": (ni, nj, nk) nodes, "points": (nk, nj, ni, 3), "cells": {name: (nk-1, nj-1, ni-1)
    or (nk-1, nj-1, ni-1, 3)}}."""
    data = open(path, "rb").read()
    head_end = data.index(APPENDED)
    base = data.index(b"_", head_end) + 1
    assert data[head_end + len(APPENDED):base - 1].strip() == b"", "text before the raw data"
    assert data.endswith(TRAILER), "the file does not end with the appended block's end tags"
    # The document without its raw bytes must be well-formed XML.
    root = ET.fromstring(data[:base - 1] + b"</AppendedData></VTKFile>")
    assert root.tag == "VTKFile", root.tag
    assert root.attrib["type"] == "StructuredGrid", root.attrib
    assert root.attrib["byte_order"] == "LittleEndian", root.attrib
    assert root.attrib["header_type"] == "UInt64", root.attrib
    grid = root.find("StructuredGrid")
    piece = grid.find("Piece")
    assert piece.attrib["Extent"] == grid.attrib["WholeExtent"], piece.attrib
    e = [int(v) for v in grid.attrib["WholeExtent"].split()]
    assert e[0] == e[2] == e[4] == 0, e
    dims = (e[1] + 1, e[3] + 1, e[5] + 1)
    ni, nj, nk = dims

    arrays = [("points", a) for a in piece.find("Points").findall("DataArray")]
    arrays += [("cells", a) for a in piece.find("CellData").findall("DataArray")]
    out = {"dims": dims, "points": None, "cells": {}}
    end = base
    for where, a in sorted(arrays, key=lambda x: int(x[1].attrib["offset"])):
        assert a.attrib["type"] == "Float64" and a.attrib["format"] == "appended", a.attrib
        comps = int(a.attrib["NumberOfComponents"])
        shape = (nk, nj, ni) if where == "points" else (nk - 1, nj - 1, ni - 1)
        start = base + int(a.attrib["offset"])
        assert start == end, "array %s starts at %d, the one before ends at %d" % (
            a.attrib["Name"], start - base, end - base)
        size = int(np.frombuffer(data, "<u8", 1, start)[0])
        count = int(np.prod(shape)) * comps
        assert size == 8 * count, "array %s: %d bytes, expected %d" % (
            a.attrib["Name"], size, 8 * count)
        values = np.frombuffer(data, "<f8", count, start + 8)
        values = values.reshape(shape + ((comps,) if comps > 1 else ()))
        end = start + 8 + size
        if where == "points":
            assert comps == 3, comps
            out["points"] = values
        else:
            assert a.attrib["Name"] not in out["cells"], "repeated " + a.attrib["Name"]
            out["cells"][a.attrib["Name"]] = values
    assert out["points"] is not None, "no points"
    assert end == len(data) - len(TRAILER), "bytes after the last array"
    return out


def read_pvd(path):
    """[(timestep, file), ...] in file order."""
    root = ET.parse(path).getroot()
    assert root.tag == "VTKFile" and root.attrib["type"] == "Collection", root.attrib
    return [(float(d.attrib["timestep"]), d.attrib["file"])
            for d in root.find("Collection").findall("DataSet")]
