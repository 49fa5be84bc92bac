"""Python exceptions for the statuses of the C library."""

from __future__ import annotations

import enum

from . import _capi


class Status(enum.IntEnum):
    """A `PsmStatus` of the C library (the per-row `status` column holds these codes)."""

    OK = _capi.PSM_OK
    NULL_POINTER = _capi.PSM_ERR_NULL_POINTER
    INVALID_ARGUMENT = _capi.PSM_ERR_INVALID_ARGUMENT
    OUT_OF_RANGE = _capi.PSM_ERR_OUT_OF_RANGE
    UNKNOWN_AIRCRAFT = _capi.PSM_ERR_UNKNOWN_AIRCRAFT
    BAD_DATA = _capi.PSM_ERR_BAD_DATA
    IO = _capi.PSM_ERR_IO
    NO_SOLUTION = _capi.PSM_ERR_NO_SOLUTION
    ROWS_FAILED = _capi.PSM_ERR_ROWS_FAILED
    INTERNAL = _capi.PSM_ERR_INTERNAL


def status_string(status: int) -> str:
    """The C library's short description of a status code (`psm_status_string`)."""
    return _capi.lib.psm_status_string(int(status)).decode()


class PsmError(ValueError):
    """A call to libpsmodel failed as a whole.

    Attributes: ``status`` (a :class:`Status`, or the raw code if unknown), ``message``
    (the library's message: the function, the argument or field, its value and the
    allowed range).
    """

    def __init__(self, status: int, message: str):
        try:
            self.status: Status | int = Status(status)
        except ValueError:
            self.status = status
        self.message = message
        name = self.status.name if isinstance(self.status, Status) else str(status)
        super().__init__(f"{message} [{name}: {status_string(status)}]")


class UnknownAircraftError(PsmError, KeyError):
    """No aircraft with this type code (the message suggests near matches)."""

    def __str__(self) -> str:  # KeyError would quote the message
        return ValueError.__str__(self)


def last_error(status: int) -> PsmError:
    """The exception for a failed call, with this thread's `psm_last_error_message`."""
    message = _capi.lib.psm_last_error_message().decode(errors="replace")
    cls = UnknownAircraftError if status == Status.UNKNOWN_AIRCRAFT else PsmError
    return cls(status, message)


def check(status: int) -> None:
    """Raises the exception for `status` unless it is PSM_OK."""
    if status != _capi.PSM_OK:
        raise last_error(status)
