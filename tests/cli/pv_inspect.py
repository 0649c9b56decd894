# pvbatch script (ParaView's Python): opens each file as ParaView's File > Open does (the reader
# ParaView picks for the name) and prints one JSON line per file: the reader's class, the cell
# and point counts (over all blocks of a collection), the cell and field array names.
# usage: pvbatch pv_inspect.py FILE...
import json
import sys

from paraview.simple import OpenDataFile

for path in sys.argv[1:]:
    r = OpenDataFile(path)
    if r is None:
        print(json.dumps({"file": path, "reader": None}))
        continue
    r.UpdatePipeline()
    di = r.GetDataInformation()
    print(json.dumps({
        "file": path,
        "reader": r.GetXMLName(),
        "cells": di.GetNumberOfCells(),
        "points": di.GetNumberOfPoints(),
        "celldata": sorted(r.CellData.keys()),
        "pointdata": sorted(r.PointData.keys()),
        "fielddata": sorted(r.FieldData.keys()),
    }), flush=True)
