"""The replay's inner iteration is that of the forced oscillations (``cfd oscillate``), which converges
on the SACCON coarse grid (docs/unsteady.md): the same declaration
(:class:`cfd.motion.settings.InnerIterationSettings`), the same defaults, the same linear-solver
settings (:func:`saccon_fdm.oscillation.run.inner_control`).
"""
from __future__ import annotations

import pytest

from cfd.fields import SettingsError
from cfd.motion.settings import INNER_FIELDS, inner_settings
from saccon_fdm.oscillation.run import OscillationSettings
from saccon_fdm.replay.run import ReplaySettings


def test_replay_and_oscillation_share_the_inner_iteration_settings():
    r, o = ReplaySettings(), OscillationSettings(k=0.1)
    assert inner_settings(r) == inner_settings(o)
    assert r.inner_freeze_limiter == 0 and r.inner_local_cfl and r.inner_cfl == o.inner_cfl
    assert {"inner_freeze_limiter", "inner_local_cfl", "inner_cfl"} <= set(INNER_FIELDS)


@pytest.mark.parametrize("kw, message", [({"freeze_from": "x"}, "freeze_from = 'x'"),
                                         ({"keep_checkpoints_s": (-1.0,)}, "keep_checkpoints_s = (-1.0,)")])
def test_checkpoint_settings_are_validated(kw, message):
    with pytest.raises(SettingsError, match=message.replace("(", r"\(").replace(")", r"\)")):
        ReplaySettings(**kw)
