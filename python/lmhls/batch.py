"""Many image pairs on a Dask cluster: ``lmhls refine --pairs LIST`` scaled out with Dask distributed.

Command line::

    python -m lmhls.batch PAIRS [--scheduler ADDRESS | --workers N] [--out FILE [--resume [--retry-failed]]]
                          [image options of lmhls refine, e.g. --max-size 1600 --mutual]

``PAIRS`` has the format of ``lmhls refine --pairs``: one ``IMG1 IMG2`` per line, ``#`` comments and blank
lines allowed, relative paths taken relative to the list's folder. Each pair runs
:func:`lmhls.refine_images` on a Dask worker; one JSON line per pair is streamed in list order (to FILE or
stdout) with the fields of the CLI's batch lines: the pair's report plus ``pair`` (0-based index) and
``line`` (line number in PAIRS), or for a failed pair ``pair``, ``line``, ``image1``, ``image2``, ``error``
(the CLI's message) and ``exit_code``. A failed pair does not stop the batch. The exit code is 0 when every
pair succeeded, 8 (the CLI's partial-batch code) otherwise.

``--resume`` continues a partial FILE: the complete lines it holds for this list are kept and their pairs
skipped, a torn last line (an interrupted write) is dropped, and the batch appends the rest. With
``--retry-failed`` the pairs that failed are run again; the new FILE replaces the old one only when the
run completes, so an interrupted retry loses nothing. A FILE that belongs to a different list is refused.

The workers need lmhls installed (``pip install .``) and the images at the paths the list names.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Optional, TextIO, Union

from . import _core
from .errors import Error, UsageError

__all__ = ["PairItem", "BatchSummary", "read_pairs", "run_batch", "main"]

PARTIAL_BATCH_EXIT_CODE = 8
_BAR_WIDTH = 30


@dataclass(frozen=True)
class PairItem:
    """One listed pair: ``index`` (0-based, among listed pairs), ``line`` (1-based line in the list), the
    resolved image paths, or ``parse_error`` for a line that does not hold two paths."""

    index: int
    line: int
    image1: str = ""
    image2: str = ""
    parse_error: str = ""


@dataclass(frozen=True)
class BatchSummary:
    """What a batch did: pairs listed, kept from a previous partial output, run now, failed in the whole
    output, and the exit code (0, or 8 when a pair failed)."""

    pairs: int
    kept: int
    computed: int
    failed: int
    exit_code: int


def read_pairs(path: Union[str, "os.PathLike[str]"]) -> list[PairItem]:
    """Parses a pair list with the reader of ``lmhls refine --pairs`` (host/image/batch.cpp): the same
    items, and for a missing or empty list the same error classes and messages."""
    return [PairItem(index, line, os.fsdecode(image1), os.fsdecode(image2), parse_error)
            for index, (line, image1, image2, parse_error) in enumerate(_core.read_pair_list(os.fsencode(path)))]


def _dump(obj: dict) -> str:
    # The CLI's lines are nlohmann::json dumps: compact, keys sorted, UTF-8.
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def _error_line(item: PairItem, exit_code: int, message: str) -> str:
    obj: dict[str, Any] = {"pair": item.index, "line": item.line}
    if not item.parse_error:
        obj["image1"], obj["image2"] = item.image1, item.image2
    obj["error"], obj["exit_code"] = message, exit_code
    return _dump(obj)


def refine_pair(item: PairItem, options: dict) -> tuple[str, bool]:
    """Runs one pair (on a worker): its JSON line and whether it failed. Never raises for a bad pair."""
    from . import refine_images

    if item.parse_error:
        return _error_line(item, 4, item.parse_error), True
    try:
        report = refine_images(item.image1, item.image2, **options).report
    except Error as e:
        return _error_line(item, e.exit_code, str(e)), True
    except Exception as e:  # noqa: BLE001 - a worker-side bug must not end the batch either
        return _error_line(item, 1, f"internal error: {e}"), True
    report["pair"], report["line"] = item.index, item.line
    return _dump(report), False


def _set_opencv_threads(n: int) -> None:
    _core.set_opencv_threads(n)


def _check_options(options: dict) -> None:
    """Option errors surface once, before any pair runs, as the CLI checks its command line first: the
    check refine_images makes of its options before it opens an image."""
    single = sorted({"out", "matches_out", "draw"} & {k for k, v in options.items() if v is not None})
    if single:
        raise UsageError(f"{', '.join(single)} write one pair's results: not available in a batch")
    _core.check_image_options(options)


def _kept_lines(out: Path, items: list[PairItem]) -> tuple[list[str], int]:
    """The complete result lines of `out` for `items`, in order, and the byte length they take."""
    data = out.read_bytes()
    kept: list[str] = []
    offset = 0
    while offset < len(data):
        end = data.find(b"\n", offset)
        if end < 0:  # torn last line: an interrupted write
            break
        raw = data[offset:end].decode("utf-8", errors="surrogateescape")
        k = len(kept)
        where = f"{out}:{k + 1}"
        try:
            record = json.loads(raw)
        except ValueError:
            raise UsageError(f"{where}: not a result line of lmhls.batch: refusing to resume into it") from None
        if k >= len(items):
            raise UsageError(f"{where}: more result lines than {len(items)} listed pairs: not an output of this list")
        item = items[k]
        listed = (item.index, item.line, item.image1 or None, item.image2 or None)
        found = (record.get("pair"), record.get("line"), record.get("image1"), record.get("image2"))
        if listed != found:
            raise UsageError(f"{where}: pair {found[0]} (line {found[1]}: {found[2]} {found[3]}) is not the list's "
                             f"pair {k} (line {item.line}: {item.image1} {item.image2}): not an output of this list")
        kept.append(raw)
        offset = end + 1
    return kept, offset


def _failed(line: str) -> bool:
    return "error" in json.loads(line)


class _Progress:
    def __init__(self, stream: Optional[TextIO], total: int):
        self.stream, self.total, self.done, self.failed = stream, total, 0, 0
        self.tty = bool(stream) and hasattr(stream, "isatty") and stream.isatty()

    def count(self, failed: bool, index: Optional[int] = None, quiet: bool = False) -> None:
        self.done += 1
        self.failed += failed
        if quiet or self.stream is None:
            return
        filled = _BAR_WIDTH * self.done // self.total
        bar = f"[{'#' * filled}{'.' * (_BAR_WIDTH - filled)}] {self.done}/{self.total} pairs, {self.failed} failed"
        if self.tty:
            self.stream.write("\r" + bar + ("\n" if self.done == self.total else ""))
        else:
            self.stream.write(bar + (f"  (failed: pair {index})" if failed else "") + "\n")
        self.stream.flush()


def run_batch(
    pairs: Union[str, "os.PathLike[str]", Iterable[PairItem]],
    *,
    client: Any = None,
    scheduler: Optional[str] = None,
    workers: Optional[int] = None,
    out: Union[str, "os.PathLike[str]", TextIO, None] = None,
    resume: bool = False,
    retry_failed: bool = False,
    window: Optional[int] = None,
    opencv_threads: Optional[int] = 1,
    progress: Optional[TextIO] = sys.stderr,
    **options: Any,
) -> BatchSummary:
    """Maps :func:`lmhls.refine_images` over the listed pairs on Dask workers, streaming one JSON line per
    pair in list order.

    Args:
        pairs: a pair list file (format of ``lmhls refine --pairs``) or items from :func:`read_pairs`.
        client: a ``distributed.Client``; else ``scheduler`` (an address such as ``tcp://host:8786``); else
            a ``LocalCluster`` of ``workers`` single-threaded worker processes (default: all cores), closed
            at the end.
        out: a file path (required for ``resume``) or a text stream; None: ``sys.stdout``.
        resume, retry_failed: continue a partial output file (see the module's documentation).
        window: pairs in flight at once (default 4 per worker thread), which bounds memory on the client.
        opencv_threads: OpenCV threads per worker process (1, as ``lmhls refine --pairs`` with several jobs:
            one pair per core is faster than one pair over all cores); None leaves OpenCV's default.
        progress: where the progress bar goes (None: nowhere).
        **options: :func:`lmhls.refine_images`'s options, the same for every pair.

    Raises:
        UsageError: a bad option, ``resume`` without an output file, an existing output without
        ``resume``, or an output that belongs to another list. InputMissingError / InputMalformedError:
        the list itself is missing or lists no pair.
    """
    items = list(pairs) if not isinstance(pairs, (str, os.PathLike)) else read_pairs(pairs)
    if not items:
        raise UsageError("run_batch: no pair to run")
    _check_options(options)
    out_path = Path(out) if isinstance(out, (str, os.PathLike)) else None
    if resume and out_path is None:
        raise UsageError("--resume needs --out FILE (a partial output to continue)")
    if out_path is not None and out_path.exists() and not resume:
        raise UsageError(f"{out_path}: exists; pass --resume to continue it, or remove it")

    kept: list[str] = []
    kept_bytes = 0
    if resume and out_path is not None and out_path.exists():
        kept, kept_bytes = _kept_lines(out_path, items)
    rewrite = retry_failed and any(_failed(line) for line in kept)
    saved: dict[int, str] = {}
    if rewrite:  # keep the good lines, recompute the failed ones, write a new file
        saved = {k: line for k, line in enumerate(kept) if not _failed(line)}
        kept = []

    # Output stream: appended after the kept prefix, or a new file that replaces `out` when complete.
    tmp_path: Optional[Path] = None
    if out_path is None:
        stream: TextIO = out if out is not None else sys.stdout  # type: ignore[assignment]
    elif rewrite:
        tmp_path = out_path.with_name(out_path.name + ".retry")
        stream = open(tmp_path, "w", encoding="utf-8", errors="surrogateescape")
    else:
        if out_path.exists():
            with open(out_path, "r+b") as f:  # drop a torn last line
                f.truncate(kept_bytes)
        stream = open(out_path, "a", encoding="utf-8", errors="surrogateescape")

    bar = _Progress(progress, len(items))
    for line in kept:
        bar.count(_failed(line), quiet=True)
    todo = [item for item in items[len(kept):] if item.index not in saved]

    own_client = own_cluster = None
    try:
        if todo:
            if client is None:
                try:
                    from distributed import Client, LocalCluster
                except ImportError:
                    raise UsageError("lmhls.batch needs Dask distributed: python3 -m pip install dask distributed") from None

                if scheduler is not None:
                    client = own_client = Client(scheduler)
                else:
                    own_cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1)
                    client = own_client = Client(own_cluster)
            if opencv_threads is not None:
                client.run(_set_opencv_threads, opencv_threads)
        _stream_results(client, items, len(kept), saved, todo, options, window, stream, bar)
        if tmp_path is not None:
            stream.close()
            os.replace(tmp_path, out_path)  # type: ignore[arg-type]
    finally:
        if out_path is not None and not stream.closed:
            stream.close()
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    code = PARTIAL_BATCH_EXIT_CODE if bar.failed else 0
    return BatchSummary(len(items), len(kept) + len(saved), len(todo), bar.failed, code)


def _stream_results(client, items, start, saved, todo, options, window, stream, bar) -> None:
    results: dict[int, tuple[str, bool]] = {}
    next_out = start

    def flush() -> None:
        nonlocal next_out
        while next_out < len(items):
            if next_out in saved:
                stream.write(saved[next_out] + "\n")
                bar.count(_failed(saved[next_out]), quiet=True)
            elif next_out in results:
                line, failed = results.pop(next_out)
                stream.write(line + "\n")
            else:
                break
            next_out += 1
        stream.flush()

    flush()
    if not todo:
        return
    from distributed import as_completed

    queue = deque(todo)
    threads = sum(client.nthreads().values()) or 1
    limit = window or 4 * threads
    index_of: dict[Any, PairItem] = {}
    running = as_completed()

    def submit() -> None:
        item = queue.popleft()
        future = client.submit(refine_pair, item, options, pure=False, key=f"lmhls-pair-{item.index}-{id(running)}")
        index_of[future] = item
        running.add(future)

    for _ in range(min(limit, len(queue))):
        submit()
    for future in running:
        item = index_of.pop(future)
        try:
            line, failed = future.result()
        except Exception as e:  # noqa: BLE001 - a lost worker fails this pair only
            line, failed = _error_line(item, 1, f"worker failed: {type(e).__name__}: {e}"), True
        results[item.index] = (line, failed)
        bar.count(failed, item.index)
        if queue:
            submit()
        flush()


def _options_from_args(extra: list[str]) -> dict:
    """``--max-size 1600 --mutual`` -> {"max_size": "1600", "mutual": True}: the CLI's image options as
    refine_images keywords (values stay strings; the CLI's parser converts and checks them)."""
    options: dict[str, Any] = {}
    k = 0
    while k < len(extra):
        token = extra[k]
        if not token.startswith("--") or token == "--":
            raise UsageError(f"unexpected argument '{token}' (image options are --name VALUE or --flag)")
        name, eq, value = token[2:].partition("=")
        key = name.replace("-", "_")
        if eq:
            options[key] = value
        elif k + 1 < len(extra) and not extra[k + 1].startswith("--"):
            options[key] = extra[k + 1]
            k += 1
        else:
            options[key] = True
        k += 1
    return options


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m lmhls.batch",
        description="Refine F for every pair of a list on a Dask cluster; one JSON line per pair, in order. "
        "Other options are lmhls refine's image options (--max-size, --mutual, --loss, ...).",
    )
    parser.add_argument("pairs", help="pair list: one 'IMG1 IMG2' per line (format of lmhls refine --pairs)")
    parser.add_argument("--scheduler", help="address of a Dask scheduler, e.g. tcp://host:8786")
    parser.add_argument("--workers", type=int, help="without --scheduler: local worker processes (default: cores)")
    parser.add_argument("--out", help="write the JSON lines to FILE instead of stdout")
    parser.add_argument("--resume", action="store_true", help="continue a partial --out FILE")
    parser.add_argument("--retry-failed", action="store_true", help="with --resume: run failed pairs again")
    parser.add_argument("--window", type=int, help="pairs in flight at once (default: 4 per worker thread)")
    args, extra = parser.parse_known_args(argv)
    try:
        options = _options_from_args(extra)
        summary = run_batch(args.pairs, scheduler=args.scheduler, workers=args.workers, out=args.out,
                            resume=args.resume, retry_failed=args.retry_failed, window=args.window, **options)
    except Error as e:
        print(f"lmhls.batch: {e}", file=sys.stderr)
        return e.exit_code
    except TypeError as e:  # an unknown image option
        print(f"lmhls.batch: {e}", file=sys.stderr)
        return 2
    return summary.exit_code


if __name__ == "__main__":
    sys.exit(main())
