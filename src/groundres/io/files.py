"""Reading and writing files safely: regular files only, bounded sizes and nesting, one overwrite rule.

Every file groundres reads (a model file, a speed profile, a record) goes through
:func:`read_regular_file`: it refuses anything that is not a regular file (a FIFO would
block the read forever, ``/dev/zero`` would fill the memory) without blocking on it, and
reads at most a stated number of bytes. :func:`read_toml` adds the parse, with the
nesting of arrays and tables bounded.

Every file groundres writes follows one rule (:func:`check_output`, before anything is
computed, and again when the file is replaced): nothing that is not a regular file is
ever replaced (a device node, a FIFO, a folder; through a symbolic link, the file it
points at is replaced and the link kept); an existing regular file is replaced
only when the writer recognises it as its own kind of output (``own``), or when the user
says ``--overwrite``; the folder must exist and be writable.
"""

from __future__ import annotations

import contextlib
import os
import re
import stat
import uuid

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: the same parser as the tomli package
    import tomli as tomllib

from ..errors import ModelError

__all__ = ["file_path", "read_regular_file", "read_regular_text", "read_toml", "check_output",
           "temporary_path", "final_target", "replacing", "MAX_MODEL_BYTES", "MAX_DEPTH",
           "kind_of", "is_netcdf"]

#: the largest model file read (a model with every optional table is a few kB)
MAX_MODEL_BYTES = 1 << 20
#: the deepest nesting of arrays and tables a model file may have
MAX_DEPTH = 16


def kind_of(mode: int) -> str:
    """What a file is, in words, from its ``st_mode``."""
    for test, word in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return word
    return "not a regular file"


def is_netcdf(path) -> bool:
    """The file starts as a netCDF file does: classic (``CDF``) or netCDF-4 (HDF5). A file
    that does not is judged here, before xarray, whose message for it is advice to install
    IO backends."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(8)
    except OSError:
        return False
    return head[:3] == b"CDF" or head == b"\x89HDF\r\n\x1a\n"


def file_path(path, what: str = "file") -> str:
    """``path`` as a string: ModelError for anything but a str or os.PathLike (an int or
    None reached os.fspath's TypeError)."""
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise ModelError(f"a {what} must be given by its path (str or os.PathLike), got "
                         f"{type(path).__name__} {path!r}"[:200])
    return os.fspath(path)


def read_regular_file(path, *, what: str = "file", max_bytes: int = MAX_MODEL_BYTES) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes`` (ModelError otherwise).

    The file is opened without blocking (``O_NONBLOCK``: a FIFO with no writer would
    otherwise hang the open) and checked with ``fstat`` before anything is read.
    """
    path = file_path(path, what)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:           # an empty path, quoted, lest the message lose it
        raise ModelError(f"{path or repr(path)}: {what} not found") from None
    except IsADirectoryError:
        raise ModelError(f"{path}: is a folder, not a {what}") from None
    except OSError as exc:
        raise ModelError(f"{path}: cannot read {what}: {exc.strerror}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise ModelError(f"{path}: is {kind_of(info.st_mode)}, not a {what} (only regular "
                             f"files are read)")
        if info.st_size > max_bytes:
            raise ModelError(f"{path}: {what} is {info.st_size} bytes, more than the "
                             f"{max_bytes} read")
        with os.fdopen(fd, "rb", closefd=False) as fh:
            data = fh.read(max_bytes + 1)
    finally:
        os.close(fd)
    if len(data) > max_bytes:
        raise ModelError(f"{path}: {what} is more than the {max_bytes} bytes read")
    return data


def read_regular_text(path, *, what: str = "file", kind: str = "text",
                      max_bytes: int = MAX_MODEL_BYTES) -> str:
    """The UTF-8 text of the regular file ``path`` (:func:`read_regular_file`), a leading
    byte-order mark skipped (an editor's or a spreadsheet's); ModelError naming the file and
    the first byte that is not UTF-8 otherwise. ``kind``: the format, for the message."""
    data = read_regular_file(path, what=what, max_bytes=max_bytes)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ModelError(f"{os.fspath(path)}: not a text file ({kind} is UTF-8; byte "
                         f"{exc.start} is not)") from None


def _depth(value, limit: int) -> int:
    """How deep ``value``'s dicts and lists nest, counted up to ``limit + 1`` (then it
    stops): a loop, not a recursion, since tomllib builds dotted keys and table headers
    (``[a.a.a...]``) thousands deep without recursing, which a recursion here could not
    measure (RecursionError)."""
    deepest, stack = 0, [(value, 0)]
    while stack:
        item, level = stack.pop()
        if isinstance(item, (dict, list)):
            level += 1
            deepest = max(deepest, level)
            if deepest > limit:
                return deepest
            stack.extend((v, level) for v in (item.values() if isinstance(item, dict)
                                              else item))
        else:
            deepest = max(deepest, level)
    return deepest


def _quoted_line(text: str, exc) -> str:
    """``: 'line text'`` of the line a TOML error names (tomllib gives its number only; a
    repeated key's message does not say which key), or nothing."""
    found = re.search(r"at line (\d+)", str(exc))
    lines = text.splitlines()
    if found is None or not 1 <= int(found.group(1)) <= len(lines):
        return ""
    line = lines[int(found.group(1)) - 1].strip()
    return f": {line[:120]!r}" if line else ""


def read_toml(path, *, what: str = "model file") -> dict:
    """The parsed TOML of a regular file of at most :data:`MAX_MODEL_BYTES`, nested at most
    :data:`MAX_DEPTH` deep (ModelError naming the file otherwise)."""
    text = read_regular_text(path, what=what, kind="TOML")
    try:
        parsed = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"{path}: not valid TOML: {exc}{_quoted_line(text, exc)}") from None
    except RecursionError:
        raise ModelError(f"{path}: arrays or tables nested too deep (at most {MAX_DEPTH} "
                         f"levels)") from None
    if _depth(parsed, MAX_DEPTH) > MAX_DEPTH:
        raise ModelError(f"{path}: arrays or tables nested too deep (at most {MAX_DEPTH} "
                         f"levels)")
    return parsed


def temporary_path(path) -> str:
    """A fresh temporary name next to ``path``, with its ending (a writer that goes by the
    suffix, matplotlib's or xarray's, picks the same format) and this process's id (a
    study's store tells a killed process's leftovers from a running one's by it)."""
    head, tail = os.path.split(os.fspath(path))
    return os.path.join(head, f".tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}-{tail}")


def _regular_or_absent(path, option: str | None = None, given=None) -> None:
    """ModelError unless ``path`` is absent or a regular file: what a writer may replace
    (``save_model(model, '/dev/null')`` renamed a regular file onto the device node).
    ``given``: the link the user named, whose target ``path`` is (named in the message)."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        return
    except OSError as exc:
        raise ModelError(f"{option + ' ' if option else ''}{path!r}: cannot use it: "
                         f"{exc.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        link = f" (a link to {path!r})" if given is not None and given != path else ""
        raise ModelError(f"{option + ' ' if option else ''}{given or path!r}{link} is "
                         f"{kind_of(info.st_mode)}: groundres never replaces anything but a "
                         f"regular file")


def final_target(path) -> str:
    """The file a write to ``path`` replaces: ``path`` itself, or where ``path`` is a
    symbolic link, the file its chain of links ends at (as an editor writes through a link:
    the rename onto the link replaced the link itself by a regular file, and the file it
    pointed at kept its old content). A dangling link's target is the file created; a loop
    of links is left as it is, for the stat that follows to refuse (ELOOP)."""
    path = os.fspath(path)
    return os.path.realpath(path) if os.path.islink(path) else path


@contextlib.contextmanager
def replacing(path):
    """A :func:`temporary_path` of ``path``, renamed onto ``path`` when the block ends and
    removed if it raises: an interrupted or failed write (Ctrl-C, SIGTERM, a full disk)
    leaves the old file or none, never part of a new one. Through a symbolic link, the
    file it points at is replaced (:func:`final_target`), the temporary next to it (a
    rename is atomic within one folder only) and the link kept."""
    given = os.fspath(path)
    path = final_target(given)
    _regular_or_absent(path, given=given)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):       # the open of the temporary named only itself
        raise ModelError(f"{path!r}: cannot write it: its folder {folder!r} does not exist")
    tmp = temporary_path(path)
    try:
        yield tmp
        _regular_or_absent(path, given=given)
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def check_output(option: str, path, suffixes: tuple, *, own=None,
                 overwrite: bool = False, overwrite_option: str = "--overwrite") -> None:
    """ModelError unless ``path`` may be written (module docstring), checked before computing.

    Parameters
    ----------
    option : str
        The option that named the file (``--out``), for the message; a Python
        function gives its parameter's name (``out``).
    suffixes : tuple of str
        The endings allowed (``(".html", ".htm")``).
    own : callable, optional
        ``own(path) -> bool``: the existing file is this writer's own kind of output (a
        report it wrote, a netCDF file of a sweep), which it may replace.
    overwrite : bool
        The user allows replacing an existing regular file of any kind.
    overwrite_option : str or None
        How the message names that permission: ``--overwrite`` on the command line,
        ``overwrite=True`` for a Python function; None where there is none (an option
        without ``--overwrite``: the message says to remove the file or name another).
    """
    if path is None:
        return
    text = os.fspath(path)
    kind = ("an " if suffixes[0][1:2] in "aeiouh" else "a ") + " or ".join(suffixes)
    if not text.strip() or not text.lower().endswith(tuple(suffixes)):
        raise ModelError(f"{option} must name {kind} file, got {text!r}")
    _regular_or_absent(text, option)
    if os.path.exists(text):
        if not overwrite and not (own is not None and own(text)):
            who = "this command" if option.startswith("-") else "this function"
            how = f"give {overwrite_option} to replace it" if overwrite_option else \
                "remove it or name another file"
            raise ModelError(f"{option} {text!r} exists and is not an output of {who}; {how}")
    folder = os.path.dirname(os.path.abspath(final_target(text)))   # a link's target's
    if not os.path.isdir(folder):
        what = "is a file, not a folder" if os.path.exists(folder) else "does not exist"
        raise ModelError(f"{option} folder must exist, got {folder!r} (it {what})")
    probe_folder(option, folder)


def probe_folder(option: str, folder) -> None:
    """ModelError unless a file can be created in ``folder`` (tried: a permission check
    passes for root on a folder that refuses files, such as /proc)."""
    import tempfile

    if not os.access(folder, os.W_OK):
        raise ModelError(f"{option} folder must be writable, got {folder!r}")
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".groundres-probe-"):
            pass
    except OSError as exc:
        raise ModelError(f"{option} folder {folder!r} does not take new files (creating "
                         f"one there failed: {exc.strerror})") from None
