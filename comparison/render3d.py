"""Off-screen rendering of the 3D Fig. 11 with PyVista (VTK): one image per gait.

An isosurface of ``|omega| / f`` on the uniform box that :mod:`comparison.resample` gives,
coloured by a velocity component, with the body's Lagrangian points as spheres, seen
obliquely from above and behind the eel (it swims toward -x, so from +x, -y, +z).  The
images are arrays; :func:`comparison.plots.fig11_3d` lays them out with titles and the
colour bar.

Off-screen rendering needs an OpenGL context without a display: the stock VTK wheels
(9.4 and later) fall back to EGL (or OSMesa) when there is no X server.  Where that fails
the OpenGL driver may abort the process (a segmentation fault), so :func:`require_offscreen`
first renders a tiny scene in a child process and raises a :class:`RuntimeError` that says
what failed.  Without ``DISPLAY`` the EGL window is asked for first
(``VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow``: no failed X connection first), then
VTK's own choice.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

_PROBE = """
import sys
import pyvista as pv
pl = pv.Plotter(off_screen=True, window_size=(64, 48))
pl.add_mesh(pv.Sphere(), color="red")
img = pl.screenshot(return_img=True)
name = pl.ren_win.GetClassName()
pl.close()
print(name)
sys.exit(0 if img is not None and float(img.std()) > 0 else 3)
"""

_STATUS: tuple[bool, str] | None = None


def _probe(env_extra: dict, timeout: float) -> tuple[bool, str]:
    env = {**os.environ, **env_extra}
    try:
        r = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                           text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return False, f"a test render did not finish in {timeout:g} s"
    if r.returncode == 0:
        return True, r.stdout.strip().splitlines()[-1] if r.stdout.strip() else "ok"
    if r.returncode < 0:
        why = f"a test render was killed by signal {-r.returncode} (the OpenGL driver crashed)"
    elif r.returncode == 3:
        why = "a test render gave a blank image"
    else:
        tail = " | ".join(r.stderr.strip().splitlines()[-3:])
        why = f"a test render failed (exit code {r.returncode}): {tail}"
    return False, why


def offscreen_status(timeout: float = 120.0) -> tuple[bool, str]:
    """``(True, render window class)`` if PyVista renders off-screen here, else ``(False,
    why)``; tried once per process, in a child process (see the module docstring).  On
    success this process's environment gets the setting that worked."""
    global _STATUS
    if _STATUS is not None:
        return _STATUS
    tries = [{}]
    if not os.environ.get("DISPLAY") and "VTK_DEFAULT_OPENGL_WINDOW" not in os.environ:
        tries.insert(0, {"VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow"})
    reasons = []
    for extra in tries:
        ok, msg = _probe(extra, timeout)
        if ok:
            os.environ.update(extra)
            _STATUS = (True, msg)
            return _STATUS
        label = ", ".join(f"{k}={v}" for k, v in extra.items()) or "VTK's default window"
        reasons.append(f"{label}: {msg}")
    _STATUS = (False, "; ".join(reasons))
    return _STATUS


def require_offscreen() -> str:
    """The render window class that works here; raises :class:`RuntimeError` if none does."""
    ok, msg = offscreen_status()
    if not ok:
        raise RuntimeError(
            "Fig. 11 in 3D renders with PyVista off-screen, which does not work on this "
            f"machine ({msg}). It needs VTK with an off-screen OpenGL context: EGL (libEGL "
            "and a GPU or Mesa driver, as the stock vtk wheel uses without a display), "
            "OSMesa (the vtk-osmesa wheel) or an X display (DISPLAY, e.g. xvfb-run).")
    return msg


def isosurface(axes, magnitude: np.ndarray, colour: np.ndarray, level: float):
    """The surface ``magnitude = level`` of samples on the lattice ``axes`` (x, y, z, m) as a
    :class:`pyvista.PolyData` with the point array ``colour`` interpolated onto it (empty if
    the level is not reached). NaN samples count as 0."""
    import pyvista as pv

    x, y, z = (np.asarray(a, float) for a in axes)
    h = [float(a[1] - a[0]) if a.size > 1 else 1.0 for a in (x, y, z)]
    grid = pv.ImageData(dimensions=(x.size, y.size, z.size), spacing=h,
                        origin=(x[0], y[0], z[0]))
    grid.point_data["magnitude"] = np.nan_to_num(magnitude, nan=0.0).ravel(order="F")
    grid.point_data["colour"] = np.nan_to_num(colour, nan=0.0).ravel(order="F")
    if not np.nanmax(magnitude, initial=0.0) >= level:
        return pv.PolyData()
    return grid.contour([float(level)], scalars="magnitude")


def render_panel(surface, points, bounds, clim: float, cmap: str = "RdBu_r",
                 window_size=(1200, 800), point_size: float = 5.0,
                 view=(1.0, -0.9, 1.0), zoom: float = 1.3, outline: bool = False,
                 opacity: float = 1.0) -> np.ndarray:
    """One gait's image (height, width, 3) uint8: ``surface`` coloured by its ``colour``
    array on ``[-clim, clim]`` and the body ``points`` (n, 3) as dark spheres, seen along
    ``-view`` (from +x: behind the eel, which swims toward -x; -y: its right; +z: above),
    z up, fitted to the surface and the body; an x-y-z triad in the lower left corner, and
    with ``outline`` the box ``bounds`` (xmin, xmax, ymin, ymax, zmin, zmax) in grey.  An
    ``opacity`` below 1 lets the body show through the surface (VTK's default blending,
    unsorted: depth peeling lost the surface in EGL renders here)."""
    import pyvista as pv

    pl = pv.Plotter(off_screen=True, window_size=list(window_size))
    try:
        pl.set_background("white")
        fit = []
        if surface.n_points:
            pl.add_mesh(surface, scalars="colour", cmap=cmap, clim=[-clim, clim],
                        show_scalar_bar=False, smooth_shading=True, specular=0.2,
                        opacity=opacity)
            fit.append(np.reshape(surface.bounds, (3, 2)))
        if points is not None and len(points):
            p = np.asarray(points, float)[:, :3]
            pl.add_points(p, color=(0.15, 0.15, 0.15), render_points_as_spheres=True,
                          point_size=point_size)
            fit.append(np.stack([p.min(axis=0), p.max(axis=0)], axis=1))
        if outline:
            pl.add_mesh(pv.Box(bounds).outline(), color=(0.6, 0.6, 0.6), line_width=1)
        box = (np.stack([np.min([b[:, 0] for b in fit], axis=0),
                         np.max([b[:, 1] for b in fit], axis=0)], axis=1)
               if fit else np.reshape(bounds, (3, 2)))
        focal = box.mean(axis=1)
        v = np.asarray(view, float) / np.linalg.norm(view)
        pl.camera.focal_point = tuple(focal)
        pl.camera.position = tuple(focal + 10.0 * v)
        pl.camera.up = (0.0, 0.0, 1.0)
        pl.reset_camera(bounds=box.ravel())
        pl.camera.zoom(zoom)
        pl.add_axes(line_width=3, color="black", xlabel="x", ylabel="y", zlabel="z")
        img = pl.screenshot(return_img=True)
    finally:
        pl.close()
    return np.asarray(img)
