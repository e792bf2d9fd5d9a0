"""The exceptions of hoplite (docs/python.md, "Errors").

Every failure of the library comes with its messages (hl_diag records, as
:class:`hoplite.Message`); an exception carries them all and the place of the first
error: ``.file``, ``.line``, ``.component``, ``.variable``, ``.time``. Its text is the
error lines the command line prints (``model.xml:12: component 'valve': error: ...``).
"""

__all__ = ["Error", "ModelError", "ParameterError", "LimitError", "FileError",
           "SimulationError", "UsageError", "OutOfMemory", "Interrupted", "CLASSES"]


class Error(Exception):
    """A failure of the library: ``messages`` (every message, warnings included),
    ``status`` (the library's status name, ``"HL_ERR_UNIT"``) and the first error's
    ``file``, ``line`` (0 when unknown), ``component``, ``variable``, ``time``, ``text``."""

    def __init__(self, messages, status="HL_ERR_INTERNAL"):
        self.messages = list(messages)
        self.status = status
        errors = [m for m in self.messages if m.level == "error"]
        first = errors[0] if errors else (self.messages[0] if self.messages else None)
        self.file = first.file if first else None
        self.line = first.line if first else 0
        self.component = first.component if first else None
        self.variable = first.variable if first else None
        self.time = first.time if first else float("nan")
        self.text = first.text if first else status
        shown = errors or self.messages
        super().__init__("\n".join(m.formatted for m in shown) if shown else status)


class ModelError(Error):
    """The model cannot be read or built: malformed netlist or ``.hmf``, unknown type or
    name, duplicate, bad connection, unconnected port, algebraic loop."""


class ParameterError(ModelError):
    """A parameter's value or name is wrong: wrong unit, bad expression, out of range, or
    no such parameter (``Model.set``)."""


class LimitError(Error):
    """An input exceeds a configured limit (``limits={"file-size": ...}``)."""


class FileError(Error):
    """A file cannot be read or written."""


class SimulationError(Error):
    """The run failed midway (numerical failure, a component's failure) or a component
    failed to initialise. ``results`` holds what was logged up to the failure (its
    ``complete`` is False), or None when nothing ran."""

    results = None


class UsageError(Error, ValueError):
    """A call the library refuses as wrong usage."""


class OutOfMemory(Error, MemoryError):
    """The library ran out of memory (or of the results memory limit)."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped a run: ``results`` holds the samples logged so far, marked
    ``complete = False``. A KeyboardInterrupt, so that it stops a script as Ctrl-C does."""

    def __init__(self, results):
        super().__init__("the run was interrupted at t = %g s; the results so far are in "
                         ".results" % results.info["time"])
        self.results = results


# The class of each status of the library (hoplite/status.h); any other is Error.
CLASSES = {
    "HL_ERR_NOMEM": OutOfMemory,
    "HL_ERR_USAGE": UsageError,
    "HL_ERR_STATE": UsageError,
    "HL_ERR_IO": FileError,
    "HL_ERR_PARSE": ModelError,
    "HL_ERR_LIMIT": LimitError,
    "HL_ERR_UNKNOWN_TYPE": ModelError,
    "HL_ERR_UNKNOWN_NAME": ModelError,
    "HL_ERR_DUPLICATE": ModelError,
    "HL_ERR_CONNECT": ModelError,
    "HL_ERR_UNCONNECTED": ModelError,
    "HL_ERR_LOOP": ModelError,
    "HL_ERR_TYPE_TABLE": ModelError,
    "HL_ERR_UNIT": ParameterError,
    "HL_ERR_EXPR": ParameterError,
    "HL_ERR_RANGE": ParameterError,
    "HL_ERR_INIT": SimulationError,
    "HL_ERR_NUMERIC": SimulationError,
    "HL_ERR_COMPONENT": SimulationError,
    "HL_ERR_INTERNAL": Error,
    "HL_ERR_STOPPED": SimulationError,
    "HL_ERR_DENIED": ModelError,  # a plug-in or file the trust does not allow
    "HL_ERR_WRITE": FileError,  # an output file could not be written
}
