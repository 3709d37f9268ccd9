"""The cases behind the commands: a resolved config -> specs -> models -> ``(summary, Dataset)``.

One module per command: :mod:`~skisim.cases.pressure` (seed 000's statics),
:mod:`~skisim.cases.turn` (the seed-001 sledge and the seed-002 skier),
:mod:`~skisim.cases.model` (the MJCF); :mod:`~skisim.cases.common` holds the shared spec builders
and :func:`~skisim.cases.common.given`. Cases may import io (to resolve), specs, construction,
data, statics, dynamics and analysis, never commands, the CLI or plots. :mod:`skisim.api` is
the public facade over them. The submodules are imported on demand.
"""
