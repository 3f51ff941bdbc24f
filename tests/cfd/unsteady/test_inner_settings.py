"""The inner-iteration settings are declared once (cfd.motion.settings.InnerIterationSettings).

Reference: the declarations themselves; the three settings classes of dual time stepping (the
solver's control, the ``[unsteady]`` case-file section, the SACCON oscillation) must give the
same defaults and the same errors naming the field.
"""
import dataclasses

import pytest

from cfd.fields import SettingsError
from cfd.motion.settings import INNER_FIELDS, InnerIterationSettings, UnsteadySettings, inner_settings
from cfd.settings import from_dict
from cfd.solver.dual_time import UnsteadyControl
from saccon_fdm.oscillation.run import OscillationSettings


def test_one_set_of_defaults():
    base = inner_settings(InnerIterationSettings())
    assert set(base) == set(INNER_FIELDS) and "inner_cfl" in base and "inner_iterations" in base
    for obj in (UnsteadyControl(), UnsteadySettings(), OscillationSettings(k=0.1)):
        assert inner_settings(obj) == base
    for cls in (UnsteadyControl, UnsteadySettings, OscillationSettings):
        own = {f.name for f in dataclasses.fields(cls)}
        assert set(INNER_FIELDS) <= own
    c = UnsteadyControl.from_settings(OscillationSettings(k=0.1, inner_cfl=50.0), 0.2, 7)
    assert (c.dt, c.steps, c.inner_cfl) == (0.2, 7, 50.0)


@pytest.mark.parametrize("cls,kw", [(UnsteadyControl, {}), (UnsteadySettings, {}), (OscillationSettings, {"k": 0.1})])
@pytest.mark.parametrize("field,value", [("inner_iterations", 0), ("inner_cfl", -1.0), ("inner_residual_drop", 2.0),
                                         ("order", 3), ("inner_freeze_limiter", -2)])
def test_same_errors_name_the_field(cls, kw, field, value):
    with pytest.raises(SettingsError, match=field):
        cls(**kw, **{field: value})


def test_case_file_section_uses_the_declarations():
    d = {"grid": {"file": "g.p2dfmt"}, "unsteady": {"inner_cfl": 200.0, "inner_freeze_limiter": -1}}
    u = from_dict(d).unsteady
    assert u.inner_cfl == 200.0 and u.inner_freeze_limiter == -1
    with pytest.raises(SettingsError, match="unsteady.inner_local_cfl"):
        from_dict({"grid": {"file": "g.p2dfmt"}, "unsteady": {"inner_local_cfl": 1}})
    with pytest.raises(SettingsError, match="unknown key"):
        from_dict({"grid": {"file": "g.p2dfmt"}, "unsteady": {"inner_cfl_max": 1.0}})


def test_pseudo_cfl_ramp_restarts_every_step():
    """``inner_cfl_start`` 10 growing by 2 per inner iteration up to ``inner_cfl`` 50, from the
    start of each physical step (inviscid NACA 0012, 57x17, pitching; the CFL history of the
    inner iterations is the reference, exactly).
    """
    from ._airfoil import pitching

    d, _ = pitching(k=0.5, steps_per_period=24, inner_iterations=5, inner_residual_drop=1e-12,
                    inner_force_tolerance=0.0, inner_cfl=50.0, inner_cfl_start=10.0, inner_cfl_growth=2.0)
    for _ in range(2):
        d.advance()
        assert d.last_inner.cfl == [10.0, 20.0, 40.0, 50.0, 50.0, 50.0]
