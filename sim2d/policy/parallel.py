"""Parallel searches: the Monte Carlo roll-outs of one iteration on a process pool.

Within an iteration of Alg. 6, 7 or 8 the trajectory ``s_1 .. s_T`` comes from executing
π_{i-1}, which does not depend on the labels the searches produce (those only change
π_i), so the searches at the T states -- each with its K roll-outs per action -- are
independent. They run on a pool of processes, in chunks (one per worker, so that the
policy and the affordance models are pickled once per worker and iteration), and every
search draws from its own generator seeded by ``(seed, iteration, episode, t)``: the
results are bit-identical whatever the number of workers.

``workers = 1`` runs everything in this process (no pool). A Ray cluster can stand in for
the local pool with ``ray_address`` (``ray.util.multiprocessing.Pool``, the same
``map``); Ray is not a dependency of Sandy and that path is untested here.

>>> with SearchPool(1) as pool:
...     pool.map(_square_all, 10, [1, 2, 3])
[11, 14, 19]
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from types import TracebackType
from typing import Any, TypeVar

from .errors import PolicyValueError

__all__ = ["SearchPool", "default_workers"]

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    """The machine's cores (what ``--workers`` defaults to)."""
    return max(1, os.cpu_count() or 1)


def _run_chunk(args: tuple[Callable[[Any, Any], Any], Any, list[Any]]) -> list[Any]:
    fn, context, items = args
    return [fn(context, item) for item in items]


def _square_all(offset: int, x: int) -> int:
    return offset + x * x


class SearchPool:
    """A pool of ``workers`` processes (or this process alone) mapping ``fn(context, item)``.

    Use as a context manager; the processes start on the first :meth:`map` with more than
    one chunk and live until the pool closes (one pool serves every iteration).
    """

    def __init__(self, workers: int | None = None, *, ray_address: str | None = None) -> None:
        n = default_workers() if workers is None else int(workers)
        if n < 1:
            raise PolicyValueError(f"workers must be at least 1, got {workers}")
        self.workers = n
        self.ray_address = ray_address
        self._executor: Any = None

    def __enter__(self) -> SearchPool:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def close(self) -> None:
        """Stop the worker processes."""
        if self._executor is not None:
            if self.ray_address is not None:
                self._executor.close()
            else:
                self._executor.shutdown()
            self._executor = None

    def _pool(self) -> Any:
        if self._executor is None:
            if self.ray_address is not None:
                try:
                    from ray.util.multiprocessing import Pool  # type: ignore[import-not-found]
                except ImportError as exc:
                    raise PolicyValueError(
                        "--ray needs the ray package (pip install ray), which Sandy does not "
                        "install") from exc
                self._executor = Pool(processes=self.workers, ray_address=self.ray_address)
            else:
                self._executor = ProcessPoolExecutor(max_workers=self.workers)
        return self._executor

    def map(self, fn: Callable[[Any, T], R], context: Any, items: Sequence[T]) -> list[R]:
        """``[fn(context, item) for item in items]``, in order, spread over the workers.

        ``fn`` must be a module-level function and ``context`` and the items picklable.
        """
        items = list(items)
        if self.workers == 1 or len(items) <= 1:
            return [fn(context, item) for item in items]
        n = min(self.workers, len(items))
        size = -(-len(items) // n)
        chunks = [(fn, context, items[i:i + size]) for i in range(0, len(items), size)]
        out: list[R] = []
        for part in self._pool().map(_run_chunk, chunks):
            out.extend(part)
        return out
