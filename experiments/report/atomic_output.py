"""Output files of the report scripts written completely or not at all, as the program's own
(biped/support/atomic_file.hpp): into a temporary file beside the target, flushed and fsync'ed,
then renamed over it. A failure (a full disk, a killed script) leaves the previous file as it was
and no half-written file under the target's name; the error propagates, so the script exits
non-zero and the program that ran it reports the failure.
"""
import contextlib
import os


@contextlib.contextmanager
def atomic_path(path):
    """A temporary path beside `path` (same extension, for writers that choose the format by it)
    to write to; renamed over `path` when the block ends normally, removed otherwise."""
    directory, base = os.path.split(os.path.abspath(path))
    stem, extension = os.path.splitext(base)
    temporary = os.path.join(directory, f".{stem}.tmp{os.getpid()}{extension}")
    try:
        yield temporary
        with open(temporary, "rb") as written:
            os.fsync(written.fileno())
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def write_text(path, text):
    """Writes `text` to `path` atomically."""
    with atomic_path(path) as temporary:
        with open(temporary, "w") as f:
            f.write(text)
