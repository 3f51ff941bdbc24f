"""VTK XML output (ParaView-readable): structured volume blocks and wall surfaces.

- ``NAME_bK.vts``: one StructuredGrid per block, node coordinates and cell data
  (density, velocity, pressure, Mach, Cp; with a turbulence model also ``mu_t``,
  the eddy viscosity ratio mu_t / mu_inf, and the model's variables by name);
- ``NAME_surface.vtp``: PolyData of all wall faces (quads) with Cp and the
  skin-friction vector;
- ``NAME.vtm``: a MultiBlock index of the above.

Every file carries the full case settings (TOML) in an XML comment.

References
----------
Kitware, VTK File Formats (XML formats), https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _arr(name, a, ncomp=1):
    a = np.asarray(a, dtype=np.float64).ravel()
    body = " ".join(f"{x:.9g}" for x in a)
    return (f'<DataArray type="Float64" Name="{name}" NumberOfComponents="{ncomp}" format="ascii">'
            f"{body}</DataArray>\n")


def _comment(settings_toml):
    return "<!--\n" + (settings_toml or "").replace("--", "- -") + "\n-->\n"


def write_block(path, xyz, cell_fields, settings_toml=""):
    """Write one block as .vts.

    Parameters
    ----------
    xyz : ndarray, shape (3, ni, nj, nk)
        Node coordinates.
    cell_fields : dict
        name -> array (nI, nJ, nK) or (3, nI, nJ, nK).
    """
    ni, nj, nk = xyz.shape[1:]
    ext = f"0 {ni - 1} 0 {nj - 1} 0 {nk - 1}"
    pts = xyz.transpose(3, 2, 1, 0).reshape(-1, 3)  # VTK: i fastest
    out = ['<?xml version="1.0"?>\n', _comment(settings_toml),
           f'<VTKFile type="StructuredGrid" version="0.1" byte_order="LittleEndian">\n'
           f'<StructuredGrid WholeExtent="{ext}">\n<Piece Extent="{ext}">\n<Points>\n', _arr("Points", pts, 3),
           "</Points>\n<CellData>\n"]
    for name, a in cell_fields.items():
        a = np.asarray(a)
        if a.ndim == 4:
            out.append(_arr(name, a.transpose(3, 2, 1, 0).reshape(-1, a.shape[0]), a.shape[0]))
        else:
            out.append(_arr(name, a.transpose(2, 1, 0)))
    out.append("</CellData>\n</Piece>\n</StructuredGrid>\n</VTKFile>\n")
    Path(path).write_text("".join(out))


def write_surface(path, quads, cell_fields, settings_toml=""):
    """Write wall faces as .vtp.

    Parameters
    ----------
    quads : ndarray, shape (nface, 4, 3)
        Corner coordinates of each face.
    cell_fields : dict
        name -> (nface,) or (nface, 3).
    """
    n = len(quads)
    pts = quads.reshape(-1, 3)
    conn = " ".join(str(i) for i in range(4 * n))
    offs = " ".join(str(4 * (i + 1)) for i in range(n))
    out = ['<?xml version="1.0"?>\n', _comment(settings_toml),
           '<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">\n<PolyData>\n'
           f'<Piece NumberOfPoints="{4 * n}" NumberOfPolys="{n}">\n<Points>\n', _arr("Points", pts, 3),
           "</Points>\n<Polys>\n", f'<DataArray type="Int64" Name="connectivity" format="ascii">{conn}</DataArray>\n',
           f'<DataArray type="Int64" Name="offsets" format="ascii">{offs}</DataArray>\n', "</Polys>\n<CellData>\n"]
    for name, a in cell_fields.items():
        a = np.asarray(a)
        out.append(_arr(name, a, a.shape[1] if a.ndim == 2 else 1))
    out.append("</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n")
    Path(path).write_text("".join(out))


def write_multiblock(path, files, settings_toml=""):
    """Write a .vtm index of the given files (names relative to its folder)."""
    items = "".join(f'<DataSet index="{i}" file="{Path(f).name}"/>\n' for i, f in enumerate(files))
    Path(path).write_text('<?xml version="1.0"?>\n' + _comment(settings_toml) +
                          '<VTKFile type="vtkMultiBlockDataSet" version="1.0">\n<vtkMultiBlockDataSet>\n'
                          + items + "</vtkMultiBlockDataSet>\n</VTKFile>\n")


def wall_quads(system, bc):
    """Corner coordinates (nface, 4, 3) of the faces of a boundary patch."""
    p = bc.patch
    x = np.asarray(system.grid.blocks[p.block].xyz)
    ax, side = p.axis, p.side
    idx = [slice(None)] * 4
    idx[1 + ax] = -1 if side else 0
    xf = x[tuple(idx)]  # (3, n1+1, n2+1) nodes of the face
    xf = xf[:, p.lo1:p.hi1 + 1, p.lo2:p.hi2 + 1]
    c = [xf[:, :-1, :-1], xf[:, 1:, :-1], xf[:, 1:, 1:], xf[:, :-1, 1:]]
    return np.stack([a.reshape(3, -1).T for a in c], axis=1)
