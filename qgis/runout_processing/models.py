"""The run-out models a run may use, as `runout ranges --json` lists them."""

import json

from . import binary

# Used while runout cannot be asked (not installed yet): the presets of
# runout 0.1.0.
KNOWN = [
    {
        "kind": "gumbel",
        "model": "gumbel",
        "range": "western-norway",
        "u": 0.14,
        "b": 0.08,
    },
    {"kind": "regression", "model": "ab-norway"},
    {"kind": "regression", "model": "ab-austria"},
    {"kind": "regression", "model": "ab-austria-small"},
]


def listed(path):
    """The presets and sets of the runout at `path`, else KNOWN."""
    try:
        _, said, _ = binary.output([path, "ranges", "--json"])
        found = json.loads(said)
        return found if isinstance(found, list) and found else KNOWN
    except (OSError, ValueError, TypeError):
        return KNOWN


def choices(path):
    """(label, settings) for the model parameter: the presets, then the
    two that take a fit file (FIT)."""
    out = []
    for m in listed(path) if path else KNOWN:
        if m.get("kind") == "gumbel":
            out.append((
                f"Gumbel run-out ratio, range {m['range']} "
                f"(u {m.get('u')}, b {m.get('b')})",
                {"model": "gumbel", "range": m["range"]},
            ))
        else:
            out.append((
                f"Alpha-beta regression {m['model']} (0, -1, -2, +1 SD)",
                {"model": m["model"]},
            ))
    out.append((
        "Gumbel run-out ratio from a fit file (give FIT)",
        {"model": "gumbel", "fit": True},
    ))
    out.append((
        "Alpha-beta regression from a fit file (ab-fit, give FIT)",
        {"model": "ab-fit", "fit": True},
    ))
    return out
