"""Domain errors. Each names the file, the key path and what was expected."""

from __future__ import annotations

# the longest text of a ScenarioError [characters]: an input quoted in a message (a value
# pages long, a key path through a huge document) is cut there
MESSAGE_MAX_CHARS = 2000


def _bounded(text: str) -> str:
    """Return ``text`` cut to :data:`MESSAGE_MAX_CHARS` characters, saying how much was cut."""
    if len(text) <= MESSAGE_MAX_CHARS:
        return text
    return f"{text[:MESSAGE_MAX_CHARS]} … ({len(text) - MESSAGE_MAX_CHARS} characters left out)"


class HvacsimError(Exception):
    """Base class of the errors that the command line reports without a traceback."""


class ScenarioError(HvacsimError, ValueError):
    """A scenario (or a file it refers to) is malformed or inconsistent.

    Parameters
    ----------
    message
        What was expected and what was found.
    file
        The file at fault, if known.
    key
        Dotted key path inside the scenario, if known (e.g. ``battery.soc_min``).
    line
        1-based line of the key in ``file``, where the loader knows it.

    Its text is at most :data:`MESSAGE_MAX_CHARS` characters long.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        key: str | None = None,
        line: int | None = None,
    ) -> None:
        self.message = _bounded(message)
        self.file = file
        self.key = key
        self.line = line
        super().__init__(str(self))

    def __str__(self) -> str:
        """Return ``file:line, key 'a.b': message``, leaving out the parts not known."""
        where = []
        if self.file:
            where.append(f"{self.file}" + (f":{self.line}" if self.line else ""))
        if self.key:
            where.append(f"key '{self.key}'")
        prefix = ", ".join(where)
        return _bounded(f"{prefix}: {self.message}" if prefix else self.message)


class DataError(ScenarioError):
    """A time-series file that a scenario refers to is malformed."""


class TraceError(HvacsimError, ValueError):
    """A run's trace holds values that no KPI can be computed from (NaN or infinite).

    Every input is refused unless finite, so such a trace comes from a numerical failure
    of the plant or the controller; summing it would print numbers that mean nothing.
    """


class OutputExistsError(HvacsimError, FileExistsError):
    """The output folder already holds a run and overwriting was not asked for."""


class SolverUnavailableError(HvacsimError, RuntimeError):
    """The configured solver cannot be loaded on this machine."""


class KeyedError(ValueError):
    """A validation error of a model-level check that knows which key is at fault.

    The key is relative to the model being validated: dotted text (list positions as
    numbers), or a tuple of its parts when a part holds a dot itself (a sweep's
    ``grid.<dotted key>``).
    """

    def __init__(self, key: str | tuple[str | int, ...], message: str) -> None:
        self.key = key
        super().__init__(message)

    @property
    def parts(self) -> tuple[str | int, ...]:
        """The key as a tuple of mapping keys and list positions."""
        if isinstance(self.key, tuple):
            return self.key
        return tuple(int(p) if p.isdigit() else p for p in self.key.split("."))
