"""Open a flexmem triaxial.xdmf in ParaView, report what it holds and render one PNG.

    pvbatch scripts/check_xdmf.py /abs/path/to/RUN/triaxial.xdmf [--png OUT.png] [--size W H]
    headless: xvfb-run -a -s "-screen 0 1280x1280x24 -noreset" pvbatch scripts/check_xdmf.py ...
    (-noreset: without it Xvfb resets when a client leaves and the next pvbatch may fail
    with "bad X server connection")

Reads the file with the reader ParaView picks for .xdmf (XDMF3) and prints the timesteps and,
at the first and last one, every block with its points, cells and point arrays. Lines starting
with "DEFECT" name what a ParaView user would miss (e.g. particles without cells, which the
"Points" representation does not draw). The PNG (default: triaxial_check.png next to the XDMF)
shows the particles as spheres of their radius and the membrane as a surface at the last
timestep; it is drawn through the XDMF2 reader, which names the blocks particles and membrane.
Exit code 1 if the file cannot be read or holds no points.
"""
import argparse
import os
import sys

from paraview import servermanager
from paraview import simple as pv


def leaves(data):
    """Every leaf dataset of a (possibly nested) composite dataset, in order."""
    if data.IsA("vtkDataSet"):
        return [data]
    out = []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return out


def describe(reader, time):
    reader.UpdatePipeline(time)
    blocks = leaves(servermanager.Fetch(reader))
    print(f"  t = {time:g}: {len(blocks)} block(s)")
    for i, block in enumerate(blocks):
        pd = block.GetPointData()
        arrays = [pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays())]
        print(f"    block {i}: {block.GetClassName()}, {block.GetNumberOfPoints()} points, "
              f"{block.GetNumberOfCells()} cells, point arrays {arrays}")
    return blocks


def defects(blocks):
    out = []
    for i, block in enumerate(blocks):
        if block.GetNumberOfPoints() == 0:
            out.append(f"block {i} has no points")
        elif block.GetNumberOfCells() == 0:
            out.append(f"block {i} has {block.GetNumberOfPoints()} points but 0 cells (not drawn as points)")
    return out


def render(path, time, png, size):
    reader = pv.XDMFReader(FileNames=[path])
    reader.UpdatePipeline(time)
    view = pv.CreateView("RenderView")
    view.ViewSize = size
    view.ViewTime = time
    view.OrientationAxesVisibility = 0
    particles = pv.ExtractBlock(Input=reader, Selectors=["/Root/particles"])
    glyph = pv.Glyph(Input=particles, GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # the sphere source has diameter 1
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.ThetaResolution = 12
    glyph.GlyphType.PhiResolution = 8
    shown = pv.Show(glyph, view)
    shown.ColorArrayName = ["POINTS", ""]
    shown.DiffuseColor = [0.85, 0.65, 0.35]
    membrane = pv.ExtractBlock(Input=reader, Selectors=["/Root/membrane"])
    membrane.UpdatePipeline(time)
    if membrane.GetDataInformation().GetNumberOfPoints() > 0:
        shown = pv.Show(membrane, view)
        shown.Representation = "Surface With Edges"
        shown.ColorArrayName = ["POINTS", ""]
        shown.DiffuseColor = [0.3, 0.5, 0.9]
        shown.EdgeColor = [0.1, 0.2, 0.4]
        shown.Opacity = 0.3
    view.CameraPosition = [0.3, -0.3, 0.15]
    view.CameraFocalPoint = [0.0, 0.0, 0.07]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    pv.SaveScreenshot(png, view, ImageResolution=size)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("xdmf", help="absolute path of triaxial.xdmf")
    parser.add_argument("--png", help="output image (default: triaxial_check.png next to the XDMF)")
    parser.add_argument("--size", type=int, nargs=2, default=[900, 1100], metavar=("W", "H"), help="image size in pixels")
    args = parser.parse_args()
    path = os.path.abspath(args.xdmf)
    if not os.path.isfile(path):
        print(f"check_xdmf: {path} does not exist", file=sys.stderr)
        return 1
    png = os.path.abspath(args.png) if args.png else os.path.join(os.path.dirname(path), "triaxial_check.png")

    reader = pv.OpenDataFile(path)
    if reader is None:
        print(f"check_xdmf: ParaView found no reader for {path}", file=sys.stderr)
        return 1
    print(f"file: {path}")
    print(f"reader: {reader.GetXMLName()}")
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    print(f"timesteps: {len(times)} (values {times[0]:g} .. {times[-1]:g})")
    describe(reader, times[0])
    blocks = describe(reader, times[-1])
    if not blocks or all(b.GetNumberOfPoints() == 0 for b in blocks):
        print("check_xdmf: no points in the file", file=sys.stderr)
        return 1
    for d in defects(blocks):
        print(f"DEFECT ({reader.GetXMLName()}): {d}")

    render(path, times[-1], png, args.size)
    print(f"image: {png}")
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    # Skip ParaView's teardown: under Xvfb it raises GLXBadContext, whose X handler exits with 1.
    os._exit(code)
