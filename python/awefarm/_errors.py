"""The exceptions of awefarm (the extension module raises them for the library's errors)."""

from __future__ import annotations

from typing import Any


class InputError(ValueError):
    """Bad input: a scenario key, an argument or a file, as ``field = value: rule``.

    The same errors as the command line's exit code 2. ``field`` is the scenario key
    (``"bounds.omega_max_deg"``) or the argument (``"intervals"``); it is ``""`` for errors that
    are not about one field (e.g. a TOML syntax error, whose message names file, line and column).
    """

    def __init__(self, message: str, field: str = "", value: str = "", rule: str = "") -> None:
        super().__init__(message)
        self.field = field
        self.value = value
        self.rule = rule

    def __reduce__(self) -> Any:
        return (type(self), (str(self), self.field, self.value, self.rule))


class SolverError(RuntimeError):
    """A numerical solver that did not succeed (the command line's exit code 3).

    ``status`` is IPOPT's status (``"Maximum_Iterations_Exceeded"``, ``"User_Requested_Stop"``,
    ...), ``stage`` the homotopy stage that failed, ``solution`` the failed
    :class:`awefarm.Solution` (its last iterate) when there is one.
    """

    def __init__(self, message: str, status: str = "", stage: str = "",
                 solution: Any = None) -> None:
        super().__init__(message)
        self.status = status
        self.stage = stage
        self.solution = solution

    def __reduce__(self) -> Any:
        return (type(self), (str(self), self.status, self.stage, None))
