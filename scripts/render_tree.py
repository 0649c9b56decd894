#!/usr/bin/python3
"""Renders a 2D tree .vtu (and its _points.vtu) to PNG offscreen with VTK's own Python module
(Debian python3-vtk9; no ParaView). Leaves are coloured by CellData 'level', edges drawn.

  scripts/render_tree.py TREE.vtu OUT.png [--points POINTS.vtu] [--size 900]
"""
import argparse

import vtk


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tree")
    ap.add_argument("png")
    ap.add_argument("--points")
    ap.add_argument("--size", type=int, default=900)
    ap.add_argument("--title", default="")
    a = ap.parse_args()

    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(a.tree)
    reader.Update()
    grid = reader.GetOutput()
    levels = grid.GetCellData().GetArray("level")
    lo, hi = levels.GetRange()
    grid.GetCellData().SetActiveScalars("level")

    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.62, 0.0)
    lut.SetSaturationRange(0.35, 0.55)
    lut.SetValueRange(1.0, 1.0)
    lut.SetNumberOfTableValues(int(hi - lo + 1))
    lut.Build()

    mapper = vtk.vtkDataSetMapper()
    mapper.SetInputData(grid)
    mapper.SetScalarModeToUseCellData()
    mapper.SetLookupTable(lut)
    mapper.SetScalarRange(lo, hi)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0.15, 0.15, 0.2)
    actor.GetProperty().SetLineWidth(1.0)

    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    ren.AddActor(actor)
    if a.points:
        pr = vtk.vtkXMLUnstructuredGridReader()
        pr.SetFileName(a.points)
        pr.Update()
        pm = vtk.vtkDataSetMapper()
        pm.SetInputData(pr.GetOutput())
        pm.ScalarVisibilityOff()
        pa = vtk.vtkActor()
        pa.SetMapper(pm)
        pa.GetProperty().SetColor(0.05, 0.05, 0.05)
        pa.GetProperty().SetPointSize(2.5)
        pa.GetProperty().SetRepresentationToPoints()
        ren.AddActor(pa)
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle("level")
    bar.SetNumberOfLabels(int(min(hi - lo + 1, 8)))
    bar.GetTitleTextProperty().SetColor(0, 0, 0)
    bar.GetLabelTextProperty().SetColor(0, 0, 0)
    bar.SetWidth(0.08)
    bar.SetPosition(0.9, 0.1)
    ren.AddActor2D(bar)
    if a.title:
        txt = vtk.vtkTextActor()
        txt.SetInput(a.title)
        txt.GetTextProperty().SetColor(0, 0, 0)
        txt.GetTextProperty().SetFontSize(18)
        txt.SetPosition(10, a.size - 30)
        ren.AddActor2D(txt)

    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.AddRenderer(ren)
    win.SetSize(int(a.size * 1.1), a.size)
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    ren.ResetCamera()
    cam.Zoom(1.25)
    win.Render()
    shot = vtk.vtkWindowToImageFilter()
    shot.SetInput(win)
    shot.Update()
    w = vtk.vtkPNGWriter()
    w.SetFileName(a.png)
    w.SetInputConnection(shot.GetOutputPort())
    w.Write()


if __name__ == "__main__":
    main()
