#!/usr/bin/python3
"""Renders the boundary of one or more tet meshes (the OUT_boundary.vtu files `treemesh mesh`
writes) side by side to one PNG, offscreen with VTK's own Python module (Debian python3-vtk9):
triangles coloured by their CellData 'marker' (one flat colour per boundary group) or plain grey,
edges drawn thin and dark, all panels from the same camera. Run it under a virtual X server:

  xvfb-run -a /usr/bin/python3 scripts/render_boundary.py OUT.png A_boundary.vtu [B_boundary.vtu ...]
      [--titles "A" "B"] [--view X Y Z] [--up X Y Z] [--focus X Y Z] [--zoom F] [--grey]
      [--no-edges] [--size W H]

--focus  the point the camera looks at (default the first mesh's centre); with --zoom > 1 a
         close-up of it
--view   the direction from the focus to the camera (default 1 -1 0.8)
"""
import argparse

import vtk

PALETTE = [(0.90, 0.36, 0.24), (0.25, 0.52, 0.86), (0.40, 0.73, 0.35), (0.93, 0.72, 0.22),
           (0.62, 0.42, 0.80), (0.30, 0.75, 0.80), (0.85, 0.45, 0.65), (0.55, 0.55, 0.55)]


def panel(path, grey, title, edges=True):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    surface = vtk.vtkDataSetSurfaceFilter()
    surface.SetInputData(grid)
    mapper = vtk.vtkDataSetMapper()
    mapper.SetInputConnection(surface.GetOutputPort())
    marker = grid.GetCellData().GetArray("marker")
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    if marker is not None and not grey:
        lut = vtk.vtkLookupTable()
        lo, hi = marker.GetRange()
        n = int(hi - lo) + 1
        lut.SetNumberOfTableValues(n)
        for i in range(n):
            r, g, b = PALETTE[i % len(PALETTE)]
            lut.SetTableValue(i, r, g, b, 1.0)
        lut.SetTableRange(lo, hi)
        lut.Build()
        mapper.SetLookupTable(lut)
        mapper.SetScalarRange(lo, hi)
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectColorArray("marker")
        mapper.ScalarVisibilityOn()
    else:
        mapper.ScalarVisibilityOff()
        actor.GetProperty().SetColor(0.82, 0.82, 0.85)
    actor.GetProperty().SetEdgeVisibility(1 if edges else 0)
    actor.GetProperty().SetEdgeColor(0.12, 0.12, 0.16)
    actor.GetProperty().SetLineWidth(1.0)
    renderer = vtk.vtkRenderer()
    renderer.AddActor(actor)
    renderer.SetBackground(1, 1, 1)
    if title:
        text = vtk.vtkTextActor()
        text.SetInput(title)
        text.GetTextProperty().SetColor(0.1, 0.1, 0.1)
        text.GetTextProperty().SetFontSize(22)
        text.SetPosition(12, 12)
        renderer.AddActor2D(text)
    return renderer, grid.GetBounds()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("png")
    ap.add_argument("meshes", nargs="+")
    ap.add_argument("--titles", nargs="*", default=[])
    ap.add_argument("--view", type=float, nargs=3, default=[1.0, -1.0, 0.8])
    ap.add_argument("--up", type=float, nargs=3, default=[0, 0, 1])
    ap.add_argument("--focus", type=float, nargs=3, default=None)
    ap.add_argument("--zoom", type=float, default=1.0)
    ap.add_argument("--grey", action="store_true")
    ap.add_argument("--no-edges", action="store_true")
    ap.add_argument("--size", type=int, nargs=2, default=[700, 600])
    a = ap.parse_args()
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    n = len(a.meshes)
    window.SetSize(a.size[0] * n, a.size[1])
    camera = None
    for i, path in enumerate(a.meshes):
        renderer, bounds = panel(path, a.grey, a.titles[i] if i < len(a.titles) else "",
                                 not a.no_edges)
        renderer.SetViewport(i / n, 0, (i + 1) / n, 1)
        if camera is None:
            renderer.ResetCamera(bounds)
            camera = renderer.GetActiveCamera()
            focus = a.focus or [(bounds[2 * k] + bounds[2 * k + 1]) / 2 for k in range(3)]
            dist = camera.GetDistance()
            norm = sum(x * x for x in a.view) ** 0.5
            a.view = [x / norm for x in a.view]
            camera.SetFocalPoint(*focus)
            camera.SetPosition(*[focus[k] + a.view[k] * dist for k in range(3)])
            camera.SetViewUp(*a.up)
            camera.Zoom(a.zoom)
        else:
            renderer.SetActiveCamera(camera)
        window.AddRenderer(renderer)
    window.Render()
    shot = vtk.vtkWindowToImageFilter()
    shot.SetInput(window)
    shot.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(a.png)
    writer.SetInputConnection(shot.GetOutputPort())
    writer.Write()


if __name__ == "__main__":
    main()
