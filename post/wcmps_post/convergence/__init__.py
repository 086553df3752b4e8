"""Resolution convergence (issue 6): fronts and depth profiles against the particle spacing l0, the
observed order of convergence of the front at fixed times (Richardson extrapolation from the three
finest spacings with Roache's grid-convergence index), errors against the extrapolated answer and the
analytical late-time laws, speed against error with the Pareto front, and the water dam-break at
several spacings against Martin & Moyce (1952).

The report calls :func:`section` when a campaign has several spacings of the same slope and gate
method (:func:`groups`), or when a water campaign folder is given.

One module per topic: :mod:`.richardson` (observed order, GCI), :mod:`.data` (groups, sampling,
the study of one group), :mod:`.group_figures`, :mod:`.speed` (Pareto front, speed against error),
:mod:`.schemes` (implicit against explicit viscosity), :mod:`.water` (Martin & Moyce) and
:mod:`.section` (the report section).
"""

from ..common import G
from .data import (
    COMPARE_TIMES,
    compare_times,
    dam_breaks,
    cost_at,
    front_at,
    groups,
    has_study,
    has_water,
    only_water,
    scene_kind,
    study,
)
from .group_figures import error_figure, fronts_figure, profiles_figure
from .richardson import FS, describe, richardson
from .schemes import scheme_figure, scheme_pairs, scheme_row, scheme_section, shifted_difference
from .section import section
from .speed import pareto_mask, speed_error_figure
from .water import WATER_T_MAX, martin_moyce_path, water_error, water_report, water_section

#: The old private name of :func:`scene_kind`.
_kind = scene_kind

__all__ = [
    "COMPARE_TIMES", "FS", "G", "WATER_T_MAX", "compare_times", "cost_at", "dam_breaks", "describe", "error_figure",
    "front_at", "fronts_figure", "groups", "has_study", "has_water", "martin_moyce_path", "only_water",
    "pareto_mask", "profiles_figure", "richardson", "scene_kind", "scheme_figure", "scheme_pairs",
    "scheme_row", "scheme_section", "section", "shifted_difference", "speed_error_figure", "study",
    "water_error", "water_report", "water_section",
]
