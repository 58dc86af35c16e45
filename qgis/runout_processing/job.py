"""runout's job file (runout.toml): the run's settings, so that the run can
be made again from the command line (`runout run runout.toml`)."""

from qgis.core import QgsProcessingException


def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    s = str(v).replace("\\", "\\\\").replace('"', '\\"')
    return f'"{s}"'


def toml(settings, comment):
    """The job file's text: `settings` (key -> value, None left out) in
    the order given."""
    lines = [f"# {line}" for line in comment.splitlines()]
    lines += [
        f"{key} = {_value(v)}"
        for key, v in settings.items()
        if v is not None and v != ""
    ]
    return "\n".join(lines) + "\n"


def numbers(text, what):
    """'0.5, 0.9' as [0.5, 0.9]; None for an empty text."""
    text = (text or "").strip()
    if not text:
        return None
    try:
        return [
            float(x) for x in text.replace(";", ",").split(",") if x.strip()
        ]
    except ValueError:
        raise QgsProcessingException(
            f"{what}: give numbers separated by commas, not {text!r}"
        )
