"""One exception type per failure family, so callers (and the CLI) can tell bad input from bugs.

Every message names the file, key and the expected vs actual value, because the person reading
it is usually looking at a failed Snakemake job log with no other context.
"""


class ArcbenchError(Exception):
    """Base class: an expected failure caused by input, configuration or data, not by a bug."""


class ConfigError(ArcbenchError):
    """The configuration does not match its schema or names something that does not exist."""


class ChecksumMismatch(ArcbenchError):
    """Bytes whose SHA-256 differs from the pinned one; nothing was stored."""

    def __init__(self, what: str, expected: str, actual: str) -> None:
        super().__init__(
            f"{what}: sha256 mismatch: expected {expected}, got {actual}; nothing was stored"
        )
        self.expected = expected
        self.actual = actual


class UnpinnedChecksum(ArcbenchError):
    """A download without a pinned SHA-256 while `allow_unpinned` is false."""


class FetchError(ArcbenchError):
    """A download that failed after every retry (unreachable host, HTTP error, short body)."""


class CorruptObject(ArcbenchError):
    """A store object whose bytes no longer hash to its name."""


class NotAnArtifact(ArcbenchError):
    """A path that no run record produced, so it has no lineage."""
