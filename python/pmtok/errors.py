"""The exceptions pmtok raises.

Every error the C++ library reports arrives as a subclass of :class:`PmtokError` that is also the
built-in exception a Python user would expect (``OSError`` for unreadable files, ``ValueError`` for
malformed content or arguments), with the library's message, which starts with the file name when
there is one.
"""


class PmtokError(Exception):
    """Base class of every pmtok error; ``kind`` names the C++ ``pmtok::ErrorKind``."""

    kind = "error"


class ReadError(PmtokError, OSError):
    """A file could not be opened, read or written."""

    kind = "io"


class ParseError(PmtokError, ValueError):
    """A file's content (mesh, tokens) is malformed: truncated, counts that lie, bad indices, ..."""

    kind = "parse"


class UnsupportedError(PmtokError, ValueError):
    """A valid file that uses a feature pmtok does not read (Draco, glTF 1.0, external buffers in memory)."""

    kind = "unsupported"


class InvalidArgumentError(PmtokError, ValueError):
    """An argument outside what the function accepts (bins out of range, a face index out of range, ...)."""

    kind = "invalid_argument"


class InvalidSequenceError(PmtokError, ValueError):
    """A token sequence that does not decode; the message gives the token position and the reason."""

    kind = "invalid_sequence"


class MeshRejected(PmtokError, ValueError):
    """A mesh that was read but cannot be encoded.

    ``reason`` is the machine-readable cause: a cleaning rejection (``"non_manifold_edge"``,
    ``"non_manifold_vertex"``, ``"non_orientable"``, ``"empty"``, ``"non_finite"``,
    ``"degenerate_bounds"``) or ``"too_long"`` when ``max_tokens`` cannot hold the base mesh.
    ``detail`` says what and where.
    """

    kind = "rejected"

    def __init__(self, message, reason="", detail=""):
        super().__init__(message)
        self.reason = reason
        self.detail = detail
