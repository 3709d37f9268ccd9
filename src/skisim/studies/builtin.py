"""Built-in studies, available by name after ``pip install .``: ``skisim study seed001-table1``.

A built-in study is an ordinary study document (the same content as its file in ``examples/``)
provided by a module of this package, so it is packaged with the code:

- ``seed001-table1``: :mod:`skisim.studies.seed001` (the 18 cases of seed 001's Table 1 and the
  comparison table written by its post-processing hook).
- ``seed001-slope``: ``skisim.studies.seed001.SLOPE_STUDY`` (the effect of the slope's
  inclination, which seed 001 does not state).
- ``seed002-table1``: :mod:`skisim.studies.seed002` (once the skier issue lands).

An entry ``"module:NAME"`` takes the study dict ``NAME`` of the module. Otherwise the module
provides the document in one of these forms (first found wins): ``STUDY_TOML`` (TOML
text), ``study_document()`` (a function returning the parsed dict) or ``STUDY`` (a dict). Such a
document without ``postprocess`` gets the module's ``postprocess(dataset, out_dir)`` function,
if it has one.
"""

from __future__ import annotations

import copy
import importlib
import tomllib

from skisim.specs import SpecError

BUILTIN_STUDIES = {
    "seed001-table1": "skisim.studies.seed001",
    "seed001-slope": "skisim.studies.seed001:SLOPE_STUDY",
    "seed002-table1": "skisim.studies.seed002",
}


def builtin_document(name: str) -> dict:
    """The study document of built-in study ``name`` (a fresh copy)."""
    if name not in BUILTIN_STUDIES:
        raise SpecError("study", name, "unknown built-in study; built-in studies: "
                        + ", ".join(sorted(BUILTIN_STUDIES)))
    module_name, _, attribute = BUILTIN_STUDIES[name].partition(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name != module_name:
            raise
        raise SpecError("study", name,
                        f"this built-in study is not available in this version ({module_name} "
                        "is not installed)") from None
    if attribute:
        if not hasattr(module, attribute):
            raise SpecError("study", name, f"{module_name} has no {attribute} (not available in "
                            "this version)")
        document = copy.deepcopy(getattr(module, attribute))
    elif hasattr(module, "STUDY_TOML"):
        document = tomllib.loads(module.STUDY_TOML)
    elif hasattr(module, "study_document"):
        document = copy.deepcopy(module.study_document())
    elif hasattr(module, "STUDY"):
        document = copy.deepcopy(module.STUDY)
    else:
        raise SpecError("study", name, f"{module_name} defines no study document "
                        "(STUDY_TOML, study_document() or STUDY)")
    if (not attribute and "postprocess" not in document
            and callable(getattr(module, "postprocess", None))):
        document["postprocess"] = f"{module_name}:postprocess"
    document.setdefault("name", name)
    return document
