"""Opens a flexmem triaxial run in ParaView and saves a picture of its last snapshot.

    pvbatch --force-offscreen-rendering scripts/paraview_open_run.py /abs/path/out/triaxial/triaxial.xdmf \
        [--png picture.png] [--membrane-field strain_hoop] [--particle-field displacement_shear] [--snapshot -1]

Left: the membrane coloured by a membrane field (default: hoop strain since installation; or
tension_hoop, contact_pressure, ...). Right: a vertical slab through the axis (|y| < one particle
diameter) of the particles coloured by a particle field (default: displacement since the start of
shear; or mean_stress, contact_count). Fields: README.md, "Fields in triaxial.xdmf".
Headless without a display: xvfb-run -a -s "-screen 0 1600x900x24 -noreset" pvbatch ...
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

from paraview.simple import (ColorBy, CreateView, ExtractBlock, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetLayout, Render, SaveScreenshot, Show, Text, Threshold, Calculator, XDMFReader)


TITLES = {
    "strain_hoop": "hoop strain E_hoop since installation", "strain_axial": "axial strain E_zz", "strain_major": "major strain",
    "strain_minor": "minor strain", "tension_hoop": "hoop tension (N/m)", "tension_axial": "axial tension (N/m)",
    "tension_major": "major tension (N/m)", "tension_minor": "minor tension (N/m)", "contact_pressure": "contact pressure (Pa)",
    "contact_force": "membrane contact force on the specimen (N)",
    "displacement_install": "displacement since installation (m)", "displacement_shear": "displacement since the start of shear (m)",
    "mean_stress": "mean stress (Pa)", "contact_count": "contacts", "velocity": "speed (m/s)",
}


def arguments():
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("xdmf", help="a run's triaxial.xdmf (absolute path: ParaView resolves the HDF5 file next to it)")
    a.add_argument("--png", help="picture to write (default: triaxial.png next to the xdmf)")
    a.add_argument("--membrane-field", default="strain_hoop")
    a.add_argument("--particle-field", default="displacement_shear")
    a.add_argument("--snapshot", type=int, default=-1, help="snapshot index (default: the last)")
    a.add_argument("--size", default="1600x900", help="picture size in pixels, WxH")
    return a.parse_args([x for x in sys.argv[1:] if x != "--force-offscreen-rendering"])


def block(reader, name):
    return ExtractBlock(Input=reader, Selectors=["/Root/" + name])


def colour(display, view, association, field, title):
    ColorBy(display, (association, field, "Magnitude") if field.startswith("displacement") else (association, field))
    display.RescaleTransferFunctionToDataRange(False, True)
    lut = GetColorTransferFunction(field)
    lut.ApplyPreset("Viridis (matplotlib)" if field != "strain_hoop" else "Cool to Warm", True)
    display.SetScalarBarVisibility(view, True)
    bar = lut.GetScalarBar(view) if hasattr(lut, "GetScalarBar") else None
    if bar is None:
        from paraview.simple import GetScalarBar
        bar = GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.TitleFontSize, bar.LabelFontSize = 16, 14
    bar.RangeLabelFormat = "%.3g"
    lo, hi = lut.RGBPoints[0], lut.RGBPoints[-4]  # three labels inside the range: the automatic ones crowd
    bar.AutomaticLabelFormat, bar.LabelFormat = 0, "%.3g"
    bar.UseCustomLabels, bar.CustomLabels = 1, [lo + (hi - lo) * k / 4.0 for k in (1, 2, 3)]
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Any Location"
    bar.Position = [0.15, 0.03]
    bar.ScalarBarLength = 0.7


def spheres(source, view):
    """Particles drawn as spheres of their radius (Point Gaussian scaled 1:1 by the radius array)."""
    p = Show(source, view)
    p.SetRepresentationType("Point Gaussian")
    p.ScaleByArray = 1
    p.SetScaleArray = ["POINTS", "radius"]
    p.ScaleTransferFunction.RescaleTransferFunction(0.0, 1.0)
    p.ScaleTransferFunction.Points = [0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0]
    p.GaussianRadius = 1.0
    p.ShaderPreset = "Sphere"
    return p


def main():
    args = arguments()
    xdmf = os.path.abspath(args.xdmf)
    png = args.png or os.path.join(os.path.dirname(xdmf), "triaxial.png")
    width, height = (int(v) for v in args.size.split("x"))
    # The XDMF2 reader names the blocks after the grids (particles, membrane); the XDMF3 one does not.
    reader = XDMFReader(FileNames=[xdmf])
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    time = times[args.snapshot]

    # With one grid (the rigid wall: no membrane) the reader gives that grid itself, and ExtractBlock on it
    # crashes ParaView 5.11.
    grids = [g.get("Name") for g in ET.parse(xdmf).getroot().find("Domain").findall("Grid")]
    particles = block(reader, "particles") if len(grids) > 1 else reader
    particles.UpdatePipeline(time)
    membrane = block(reader, "membrane") if "membrane" in grids else None
    if membrane:
        membrane.UpdatePipeline(time)

    left = GetActiveViewOrCreate("RenderView")
    layout = GetLayout(left)
    right = CreateView("RenderView")
    layout.SplitHorizontal(0, 0.5)
    layout.AssignView(2, right)
    for v in (left, right):
        v.ViewTime = time
        v.ViewSize = [width // 2, height]
        v.OrientationAxesVisibility = 0
        v.Background = [1, 1, 1]
        if hasattr(v, "UseColorPaletteForBackground"):
            v.UseColorPaletteForBackground = 0

    has_membrane = membrane is not None and membrane.GetDataInformation().GetNumberOfPoints() > 0
    print(f"particles: {particles.GetDataInformation().GetNumberOfPoints()} points, "
          f"membrane: {membrane.GetDataInformation().GetNumberOfPoints() if has_membrane else 0} nodes")
    if has_membrane:
        m = Show(membrane, left)
        m.SetRepresentationType("Surface")
        centre = "CELLS" if args.membrane_field.startswith(("strain", "tension")) else "POINTS"
        colour(m, left, centre, args.membrane_field, TITLES.get(args.membrane_field, args.membrane_field))
    else:  # rigid boundary: no membrane, the particles on the left too
        p = spheres(particles, left)
        colour(p, left, "POINTS", args.particle_field, TITLES.get(args.particle_field, args.particle_field))

    # The slab through the axis: particles with |y| below one mean diameter.
    slab = Calculator(Input=particles, ResultArrayName="abs_y", Function="abs(coordsY)")
    slab = Threshold(Input=slab, Scalars=["POINTS", "abs_y"])
    radius = particles.PointData["radius"].GetRange()[1] if "radius" in particles.PointData.keys() else 1e-3
    if hasattr(slab, "LowerThreshold"):
        slab.LowerThreshold, slab.UpperThreshold = 0.0, 2.0 * radius
    else:
        slab.ThresholdRange = [0.0, 2.0 * radius]
    p = spheres(slab, right)
    colour(p, right, "POINTS", args.particle_field, TITLES.get(args.particle_field, args.particle_field))
    for view, text in ((left, "membrane" if has_membrane else "particles"), (right, "particles in the slab abs(y) < 2 r_max")):
        label = Text(Text=f"{text}, axial strain {time:.3g}")
        shown = Show(label, view)
        shown.Color = [0.0, 0.0, 0.0]
        shown.FontSize = 18
        shown.WindowLocation = "Upper Left Corner"

    for v in (left, right):
        Render(v)  # the first render resets the camera: place it after that one
        v.CameraPosition = [0.0, -1.0, 0.0]
        v.CameraFocalPoint = [0.0, 0.0, 0.0]
        v.CameraViewUp = [0.0, 0.0, 1.0]
        v.ResetCamera()
        v.GetActiveCamera().Dolly(0.8)  # room for the title and the colour bar
        Render(v)
    SaveScreenshot(png, layout, ImageResolution=[width, height])
    print(f"wrote {png} (snapshot {args.snapshot} of {len(times)}, axial strain {time:g})")


if __name__ == "__main__":
    main()
