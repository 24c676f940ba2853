"""Renders the last frame of an mgcd-pack run folder to a PNG, with ParaView.

    pvbatch render_run.py RUN_DIR OUT.png [--color radius|grid_level|type|coordination]
                                         [--size WIDTH HEIGHT] [--time T]

RUN_DIR is the folder mgcd-pack wrote (mgcd::io::VtuSeries): series.pvd with its frames and
box.vtu. The spheres are drawn with the Point Gaussian representation (shader preset Sphere,
scale array `radius`, no scale function, Gaussian radius 1: each point becomes a sphere of its
own radius), coloured by `--color` (default radius), inside the box's outline, at the last
time step of the series (or the one nearest to --time).

Headless: `xvfb-run -a pvbatch render_run.py ...` (Debian packages paraview, xvfb). Run it with
PYTHONPATH unset: a foreign PYTHONPATH (e.g. a pyenv one) breaks ParaView's own modules. Where
python3-paraview cannot be installed because libvtk9-dev is (the two conflict on Debian),
`.ci/install-deps --paraview` unpacks ParaView's Python modules into /opt/mgcd/paraview-python;
then run

    PYTHONPATH=/opt/mgcd/paraview-python/usr/lib/python3/dist-packages \\
        xvfb-run -a pvbatch render_run.py RUN_DIR OUT.png

Exit codes: 0 written; 2 bad arguments or a run folder without complete frames.
"""

import argparse
import os
import sys


def parse_args(argv):
    p = argparse.ArgumentParser(prog="render_run.py", description=__doc__.split("\n\n")[0],
                                exit_on_error=False)
    p.add_argument("run_dir", help="mgcd-pack output folder (series.pvd, box.vtu)")
    p.add_argument("out_png", help="PNG file to write")
    p.add_argument("--color", default="radius",
                   help="point array to colour by: radius (default), grid_level, type, "
                        "coordination, id")
    p.add_argument("--size", nargs=2, type=int, default=[1200, 900], metavar=("W", "H"),
                   help="image size in pixels (default 1200 900)")
    p.add_argument("--time", type=float, default=None,
                   help="simulated time to show (s; the nearest frame); default: the last")
    try:
        return p.parse_args(argv)
    except argparse.ArgumentError as e:
        fail(str(e))


class Failure(Exception):
    """A problem with the arguments or the run folder: one line on stderr, exit code 2."""


def fail(message):
    raise Failure(message)


def leave(code):
    # pvbatch crashes when its Python interpreter is shut down by sys.exit() while a render
    # view exists: flush and leave without the interpreter's teardown instead. A normal
    # return at the end of the script exits cleanly with status 0.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def main(argv):
    args = parse_args(argv)
    series = os.path.join(args.run_dir, "series.pvd")
    box_file = os.path.join(args.run_dir, "box.vtu")
    if not os.path.isfile(series):
        fail("'%s' has no series.pvd (not an mgcd-pack run folder?)" % args.run_dir)

    # Imported only now, so that --help and argument errors need no ParaView.
    from paraview import simple as pv

    reader = pv.PVDReader(registrationName="particles", FileName=series)
    reader.UpdatePipelineInformation()
    times = reader.TimestepValues
    if times is None or (hasattr(times, "__len__") and len(times) == 0):
        fail("'%s' lists no complete frame yet" % series)
    times = list(times) if hasattr(times, "__len__") else [float(times)]
    shown = times[-1]
    if args.time is not None:
        shown = min(times, key=lambda t: abs(t - args.time))

    view = pv.CreateView("RenderView")
    view.ViewSize = list(args.size)
    view.Background = [1.0, 1.0, 1.0]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.OrientationAxesVisibility = 0
    view.ViewTime = shown
    reader.UpdatePipeline(shown)

    arrays = reader.PointData.keys()
    if args.color not in arrays:
        fail("the frames have no point array '%s' (they have: %s)"
             % (args.color, ", ".join(sorted(arrays))))

    spheres = pv.Show(reader, view)
    spheres.SetRepresentationType("Point Gaussian")
    spheres.ShaderPreset = "Sphere"
    spheres.ScaleByArray = 1
    spheres.SetScaleArray = ["POINTS", "radius"]
    spheres.UseScaleFunction = 0
    spheres.GaussianRadius = 1.0
    pv.ColorBy(spheres, ("POINTS", args.color))
    spheres.RescaleTransferFunctionToDataRange(False, True)
    spheres.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(pv.GetColorTransferFunction(args.color), view)
    bar.Title = args.color + (" (m)" if args.color == "radius" else "")
    bar.ComponentTitle = ""
    bar.TitleColor = [0.1, 0.1, 0.1]
    bar.LabelColor = [0.1, 0.1, 0.1]

    if os.path.isfile(box_file):
        box = pv.XMLUnstructuredGridReader(registrationName="box", FileName=[box_file])
        outline = pv.Show(box, view)
        outline.SetRepresentationType("Outline")
        outline.ColorArrayName = ["POINTS", ""]
        outline.AmbientColor = [0.1, 0.1, 0.1]
        outline.DiffuseColor = [0.1, 0.1, 0.1]
        outline.LineWidth = 2.0
        bounds = box.GetDataInformation().GetBounds()
    else:
        bounds = reader.GetDataInformation().GetBounds()

    # An oblique view of the whole box, z up.
    centre = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
              0.5 * (bounds[4] + bounds[5])]
    view.CameraFocalPoint = centre
    view.CameraPosition = [centre[0] + 1.6 * (bounds[1] - bounds[0]) + 1e-9,
                           centre[1] - 2.2 * (bounds[3] - bounds[2]) - 1e-9,
                           centre[2] + 0.6 * (bounds[5] - bounds[4])]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera(False)

    out_dir = os.path.dirname(os.path.abspath(args.out_png))
    if not os.path.isdir(out_dir):
        fail("the folder of '%s' does not exist" % args.out_png)
    pv.SaveScreenshot(args.out_png, view, ImageResolution=list(args.size))
    print("render_run.py: wrote %s (t = %g s, %d frames, coloured by %s)"
          % (args.out_png, shown, len(times), args.color))


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except Failure as e:
        sys.stderr.write("render_run.py: error: %s\n" % e)
        leave(2)
    except SystemExit as e:  # argparse: --help (0) or a missing argument (2)
        leave(e.code if isinstance(e.code, int) else 2)
