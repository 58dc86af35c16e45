"""The defaults of `runout run` and `runout fit` as the runout binary
lists them (`runout defaults --json`): the plugin's parameters take their
default values and the words of their labels from there and hold none of
their own. Where no runout can be asked yet (before its first install),
the parameters are left empty, and runout takes its own defaults."""

import json

from qgis.core import QgsProcessingException

from . import binary

_listed = {}


def listed():
    """{key: default} of the runout the plugin runs, or {} where there is
    none yet, or it is too old to list them."""
    # Asked once per runout: an algorithm's labels read it a dozen times,
    # and checking the binary runs it.
    path = binary.locate()
    if path in _listed:
        return _listed[path]
    try:
        path = binary.find()
    except QgsProcessingException:
        return {}
    if path not in _listed:
        try:
            code, said, _ = binary.output([path, "defaults", "--json"])
            found = json.loads(said) if code == 0 else []
            _listed[path] = {d["key"]: d for d in found}
        except (OSError, ValueError, TypeError, KeyError):
            _listed[path] = {}
    return _listed[path]


def value(key):
    """The default of the job-file key `key`, or None."""
    entry = listed().get(key)
    return entry["value"] if entry else None


def text(key):
    """The default as runout writes it (`0.5,0.8,0.9`), or None."""
    entry = listed().get(key)
    return entry["text"] if entry else None


def words(key):
    """"default 10, or the DEM cell size where larger", for a label."""
    entry = listed().get(key)
    if not entry:
        return "empty: runout's default"
    rule = f", {entry['rule']}" if entry.get("rule") else ""
    return f"default {entry['text']}{rule}"
