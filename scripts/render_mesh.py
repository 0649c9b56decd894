#!/usr/bin/python3
"""Renders a 2D triangle mesh .vtu (as written by `treemesh mesh`) to PNG offscreen with VTK's own
Python module (Debian python3-vtk9; no ParaView). Faces are coloured by a CellData array, the
triangle edges drawn thin and dark; optionally the OUT_boundary.vtu lines (CellData 'marker') are
drawn on top, thicker, in a contrasting colour. Run it under a virtual X server:

  xvfb-run -a /usr/bin/python3 scripts/render_mesh.py MESH.vtu OUT.png
      [--color region|min_angle|max_angle|quality] [--boundary [BOUNDARY.vtu]]
      [--window X0 Y0 X1 Y1] [--size W H] [--range LO HI] [--title TEXT] [--rgb]
      [--edge-width 1] [--boundary-width 3] [--boundary-color R G B]

--color      region: one flat colour per region value with a legend; the others continuous
             (low min_angle / quality red, high blue; max_angle the other way) with a colour bar
--boundary   overlay the boundary lines; without a path, MESH.vtu's MESH_boundary.vtu
--window     show only this box of model coordinates (zoom); default the whole mesh
--size       the PNG's size in pixels; default 900 pixels wide for the mesh and the height
             that fits the shown box's aspect (plus the legend strip and the title line)
--range      the colour bar's range; default the array's range over the mesh
--rgb        write a 24-bit PNG; default an 8-bit palette PNG (near-lossless, a third the size)
"""
import argparse
import collections
import math
import os
import struct
import zlib

import vtk

EDGE_COLOR = (0.12, 0.12, 0.16)
# Light qualitative colours (ColorBrewer Set3-like) so that the dark edges stay visible.
REGION_COLORS = [(0.55, 0.83, 0.78), (1.00, 1.00, 0.70), (0.75, 0.73, 0.85), (0.98, 0.50, 0.45),
                 (0.50, 0.69, 0.83), (0.99, 0.71, 0.38), (0.70, 0.87, 0.41), (0.99, 0.80, 0.90),
                 (0.85, 0.85, 0.85), (0.74, 0.50, 0.74), (0.80, 0.92, 0.77), (1.00, 0.93, 0.44)]
TITLES = {"min_angle": "smallest\nangle (deg)", "max_angle": "largest\nangle (deg)",
          "quality": "quality\n(radius ratio)", "region": "region"}
LEGEND_W = 140   # pixels of the right strip with the colour bar / legend
TITLE_H = 40     # pixels of the top strip with the title


def read_grid(path):
    if not os.path.exists(path):
        raise SystemExit(f"render_mesh: {path}: no such file")
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def region_lut(values):
    """Indexed lookup table: one colour per distinct region value (the annotations are the
    values that indexed lookup matches)."""
    lut = vtk.vtkLookupTable()
    lut.IndexedLookupOn()
    lut.SetNumberOfTableValues(len(values))
    for i, v in enumerate(values):
        r, g, b = REGION_COLORS[i % len(REGION_COLORS)]
        lut.SetTableValue(i, r, g, b, 1.0)
        lut.SetAnnotation(vtk.vtkVariant(int(v)), f"region {int(v)}")
    return lut


def continuous_lut(lo, hi, high_is_good):
    lut = vtk.vtkLookupTable()
    # Pastel red (bad) ... blue (good), the hue sweep of render_tree.py.
    lut.SetHueRange((0.0, 0.62) if high_is_good else (0.62, 0.0))
    lut.SetSaturationRange(0.55, 0.45)
    lut.SetValueRange(1.0, 1.0)
    lut.SetNumberOfTableValues(128)
    lut.SetTableRange(lo, hi)
    lut.Build()
    return lut


def nice_ticks(lo, hi, most=8):
    """Round tick values inside [lo, hi] (steps 1, 2 or 5 times a power of ten), at most `most`."""
    span = hi - lo
    for e in range(int(math.floor(math.log10(span))) - 1, int(math.ceil(math.log10(span))) + 2):
        for m in (1, 2, 5):
            step = m * 10.0 ** e
            first = math.ceil(lo / step - 1e-9)
            last = math.floor(hi / step + 1e-9)
            if last - first + 1 <= most:
                return [round(k * step, 12) for k in range(first, last + 1)]
    return [lo, hi]


def text_props(p, size, bold=False):
    p.SetColor(0, 0, 0)
    p.SetFontSize(size)
    p.SetBold(bold)
    p.SetItalic(False)
    p.SetShadow(False)


def median_cut(colours, n):
    """Splits {colour: count} into at most n boxes, each time the box with the largest channel
    extent (weighted by the square root of its pixel count) at the weighted median of that
    channel; returns the boxes' weighted mean colours and, per colour, its box's number."""
    boxes = [list(colours.items())]
    while len(boxes) < n:
        best, score, axis = None, 0.0, 0
        for k, box in enumerate(boxes):
            if len(box) < 2:
                continue
            ext = [max(c[a] for c, _ in box) - min(c[a] for c, _ in box) for a in range(3)]
            a = max(range(3), key=lambda a: ext[a])
            sc = ext[a] * math.sqrt(sum(m for _, m in box))
            if sc > score:
                best, score, axis = k, sc, a
        if best is None:
            break
        box = sorted(boxes[best], key=lambda cm: cm[0][axis])
        total, run, cut = sum(m for _, m in box), 0, 1
        for j, (_, m) in enumerate(box[:-1]):
            run += m
            cut = j + 1
            if 2 * run >= total:
                break
        boxes[best:best + 1] = [box[:cut], box[cut:]]
    means, where = [], {}
    for k, box in enumerate(boxes):
        total = sum(m for _, m in box)
        means.append(bytes(int(round(sum(c[a] * m for c, m in box) / total)) for a in range(3)))
        for c, _ in box:
            where[c] = k
    return means, where


def write_indexed_png(path, image):
    """Writes a vtkImageData (RGB, origin bottom left) as an 8-bit palette PNG. The palette: the
    colours of flat areas (faces, colour bar, background: pixels equal to their right and upper
    neighbours) exactly, and a median cut of the others (anti-aliased edges, boundary lines and
    text); each pixel gets the nearest of its own box's colour and the flat colours. Flat-shaded
    meshes have few colours, so this is near-lossless at a third of the RGB size."""
    w, h, _ = image.GetDimensions()
    raw = bytes(memoryview(image.GetPointData().GetScalars()))
    px = [raw[i:i + 3] for i in range(0, len(raw), 3)]
    count = collections.Counter(px)
    flat = collections.Counter(px[i] for i in range(w * (h - 1))
                               if (i + 1) % w and px[i] == px[i + 1] and px[i] == px[i + w])
    palette = [c for c, m in flat.most_common(192) if m >= 8]
    index = {c: i for i, c in enumerate(palette)}
    rest = {c: m for c, m in count.items() if c not in index}
    if len(rest) <= 256 - len(palette):
        for c in rest:
            index[c] = len(palette)
            palette.append(c)
    else:
        means, where = median_cut(rest, 256 - len(palette))
        first = len(palette)
        palette += means
        flats = list(range(first))

        def d2(c, q):
            return (c[0] - q[0]) ** 2 + (c[1] - q[1]) ** 2 + (c[2] - q[2]) ** 2
        for c, k in where.items():
            index[c] = min(flats + [first + k], key=lambda i: d2(c, palette[i]))
    pix = bytes(index[c] for c in px)
    rows = b"".join(b"\0" + pix[y * w:(y + 1) * w] for y in range(h - 1, -1, -1))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 3, 0, 0, 0)))
        f.write(chunk(b"PLTE", b"".join(palette)))
        f.write(chunk(b"IDAT", zlib.compress(rows, 9)))
        f.write(chunk(b"IEND", b""))


def add_legend(ren, entries, title, height):
    """Colour swatches with their texts, in pixels of the legend strip, centred vertically."""
    step, sw, sh = 30, 30, 20
    top = int(min(height - 12, height / 2 + (len(entries) + 1) * step / 2))
    head = vtk.vtkTextActor()
    head.SetInput(title)
    text_props(head.GetTextProperty(), 16, bold=True)
    head.GetTextProperty().SetVerticalJustificationToTop()
    head.SetPosition(14, top)
    ren.AddActor2D(head)
    for k, (rgb, text) in enumerate(entries):
        y = top - (k + 1) * step - 6
        pts = vtk.vtkPoints()
        for px, py in ((0, 0), (sw, 0), (sw, sh), (0, sh)):
            pts.InsertNextPoint(14 + px, y + py, 0)
        for fill in (True, False):
            cells = vtk.vtkCellArray()
            ids = [0, 1, 2, 3] if fill else [0, 1, 2, 3, 0]
            cells.InsertNextCell(len(ids), ids)
            poly = vtk.vtkPolyData()
            poly.SetPoints(pts)
            if fill:
                poly.SetPolys(cells)
            else:
                poly.SetLines(cells)
            m = vtk.vtkPolyDataMapper2D()
            m.SetInputData(poly)
            sq = vtk.vtkActor2D()
            sq.SetMapper(m)
            sq.GetProperty().SetColor(*(rgb if fill else EDGE_COLOR))
            ren.AddActor2D(sq)
        t = vtk.vtkTextActor()
        t.SetInput(text)
        text_props(t.GetTextProperty(), 15)
        t.GetTextProperty().SetVerticalJustificationToCentered()
        t.SetPosition(14 + sw + 10, y + sh / 2)
        ren.AddActor2D(t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mesh")
    ap.add_argument("png")
    ap.add_argument("--color", choices=["region", "min_angle", "max_angle", "quality"],
                    default="region")
    ap.add_argument("--boundary", nargs="?", const="", default=None, metavar="BOUNDARY.vtu")
    ap.add_argument("--window", type=float, nargs=4, metavar=("X0", "Y0", "X1", "Y1"))
    ap.add_argument("--size", type=int, nargs=2, metavar=("W", "H"))
    ap.add_argument("--range", type=float, nargs=2, metavar=("LO", "HI"))
    ap.add_argument("--title", default="")
    ap.add_argument("--rgb", action="store_true",
                    help="write a full-colour PNG (default: 256-colour palette, much smaller)")
    ap.add_argument("--edge-width", type=float, default=1.0)
    ap.add_argument("--boundary-width", type=float, default=3.0)
    ap.add_argument("--boundary-color", type=float, nargs=3, default=(0.80, 0.0, 0.45),
                    metavar=("R", "G", "B"))
    a = ap.parse_args()

    grid = read_grid(a.mesh)
    if grid.GetNumberOfCells() == 0:
        raise SystemExit(f"render_mesh: {a.mesh}: no cells")
    arr = grid.GetCellData().GetArray(a.color)
    if arr is None:
        raise SystemExit(f"render_mesh: {a.mesh}: no CellData array '{a.color}'")
    grid.GetCellData().SetActiveScalars(a.color)

    mapper = vtk.vtkDataSetMapper()
    mapper.SetInputData(grid)
    mapper.SetScalarModeToUseCellData()
    mapper.ScalarVisibilityOn()
    bar = None      # continuous: a colour bar
    legend = None   # region: swatches, [(rgb, text)]
    if a.color == "region":
        values = sorted({int(arr.GetTuple1(i)) for i in range(arr.GetNumberOfTuples())})
        lut = region_lut(values)
        mapper.SetLookupTable(lut)
        mapper.UseLookupTableScalarRangeOn()
        if len(values) > 1:
            legend = [(lut.GetTableValue(i)[:3], f"region {v}") for i, v in enumerate(values)]
    else:
        lo, hi = a.range if a.range else arr.GetRange()
        if a.range and not lo < hi:
            raise SystemExit("render_mesh: --range needs LO < HI")
        if hi - lo < 1e-9 * max(1.0, abs(hi)):   # constant (e.g. the exact mode): a usable bar
            pad = 0.01 if a.color == "quality" else 1.0
            lo, hi = lo - pad, hi + pad
        lut = continuous_lut(lo, hi, a.color != "max_angle")
        mapper.SetLookupTable(lut)
        mapper.SetScalarRange(lo, hi)
        bar = vtk.vtkScalarBarActor()
        bar.SetLookupTable(lut)
        bar.SetTitle(TITLES[a.color])
        ticks = nice_ticks(lo, hi)
        labels = vtk.vtkDoubleArray()
        for t in ticks:
            labels.InsertNextValue(t)
        bar.SetUseCustomLabels(True)
        bar.SetCustomLabels(labels)
        step = ticks[1] - ticks[0] if len(ticks) > 1 else 1.0
        digits = max(0, -int(math.floor(math.log10(step) + 1e-9)))
        bar.SetLabelFormat(f"%.{digits}f")

    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    prop = actor.GetProperty()
    prop.EdgeVisibilityOn()
    prop.SetEdgeColor(*EDGE_COLOR)
    prop.SetLineWidth(a.edge_width)
    prop.SetAmbient(1.0)   # flat, unlit colours: the mesh lies in the plane z = 0
    prop.SetDiffuse(0.0)

    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    ren.AddActor(actor)

    if a.boundary is not None:
        bpath = a.boundary or (a.mesh[:-4] if a.mesh.endswith(".vtu") else a.mesh) + "_boundary.vtu"
        bm = vtk.vtkDataSetMapper()
        bm.SetInputData(read_grid(bpath))
        bm.ScalarVisibilityOff()
        ba = vtk.vtkActor()
        ba.SetMapper(bm)
        ba.GetProperty().SetColor(*a.boundary_color)
        ba.GetProperty().SetLineWidth(a.boundary_width)
        ba.GetProperty().SetAmbient(1.0)
        ba.GetProperty().SetDiffuse(0.0)
        ren.AddActor(ba)
    else:
        ba = None

    # The box of model coordinates to show.
    if a.window:
        x0, y0, x1, y1 = a.window
        if not (x1 > x0 and y1 > y0):
            raise SystemExit("render_mesh: --window needs X0 < X1 and Y0 < Y1")
        pad = 0.0
    else:
        b = grid.GetBounds()
        x0, x1, y0, y1 = b[0], b[1], b[2], b[3]
        pad = 0.03
    bw, bh = x1 - x0, y1 - y0
    x0, x1, y0, y1 = x0 - pad * bw, x1 + pad * bw, y0 - pad * bh, y1 + pad * bh
    bw, bh = x1 - x0, y1 - y0
    if ba:
        ba.SetPosition(0, 0, 1e-3 * max(bw, bh))   # just above the faces and their edges

    legend_w = LEGEND_W if bar or legend else 0
    title_h = TITLE_H if a.title else 0
    if a.size:
        W, H = a.size
    else:
        mw = 900
        mh = int(round(min(max(mw * bh / bw, 250), 1400)))
        W, H = mw + legend_w, mh + title_h
    mw, mh = W - legend_w, H - title_h
    if mw < 50 or mh < 50:
        raise SystemExit("render_mesh: --size too small")

    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(W, H)
    win.SetMultiSamples(8)
    ren.SetViewport(0, 0, mw / W, mh / H)
    win.AddRenderer(ren)
    if bar or legend:
        bren = vtk.vtkRenderer()
        bren.SetBackground(1, 1, 1)
        bren.SetViewport(mw / W, 0, 1, mh / H)
        if bar:
            bar.SetUnconstrainedFontSize(True)
            text_props(bar.GetTitleTextProperty(), 16, bold=True)
            text_props(bar.GetLabelTextProperty(), 15)
            bar.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
            bar.SetPosition(0.08, 0.06)
            bar.SetWidth(0.86)
            bar.SetHeight(min(0.86, 600.0 / mh))
            bar.SetBarRatio(0.22)
            bar.SetMaximumWidthInPixels(LEGEND_W)
            bar.SetVerticalTitleSeparation(8)
            bren.AddActor2D(bar)
        else:
            add_legend(bren, legend, TITLES[a.color], mh)
        win.AddRenderer(bren)
    if a.title:
        tren = vtk.vtkRenderer()
        tren.SetBackground(1, 1, 1)
        tren.SetViewport(0, mh / H, 1, 1)
        txt = vtk.vtkTextActor()
        txt.SetInput(a.title)
        text_props(txt.GetTextProperty(), 19)
        txt.GetTextProperty().SetVerticalJustificationToCentered()
        txt.SetPosition(12, title_h / 2)
        tren.AddActor2D(txt)
        win.AddRenderer(tren)

    # Parallel projection looking down -z at the box's centre, fitting the box in the viewport.
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    dist = 10.0 * max(bw, bh)
    cam.SetFocalPoint(cx, cy, 0.0)
    cam.SetPosition(cx, cy, dist)
    cam.SetViewUp(0, 1, 0)
    cam.SetParallelScale(0.5 * max(bh, bw * mh / mw))
    cam.SetClippingRange(0.5 * dist, 1.5 * dist)

    win.Render()
    shot = vtk.vtkWindowToImageFilter()
    shot.SetInput(win)
    shot.ReadFrontBufferOff()
    shot.SetInputBufferTypeToRGB()
    shot.Update()
    if a.rgb:
        w = vtk.vtkPNGWriter()
        w.SetFileName(a.png)
        w.SetCompressionLevel(9)
        w.SetInputConnection(shot.GetOutputPort())
        w.Write()
    else:
        write_indexed_png(a.png, shot.GetOutput())


if __name__ == "__main__":
    main()
