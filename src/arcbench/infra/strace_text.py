"""strace's text output, as a trace of many processes shows it: whole calls and process trees.

strace prints one line per call, prefixed by the caller's pid (`-f`). Two things make a line
less than a whole call: a call that another process's call interrupted is split into a start
and a resumed tail, and one trace may hold several jobs (a traced job server's). `joined` makes
each call one line again; `tree_lines` keeps one process tree's lines.
"""

from __future__ import annotations

import re

# A call that another process's call interrupted in the trace: `<pid> openat(... <unfinished ...>`,
# later `<pid> <... openat resumed>) = 3</abs/path>`.
_UNFINISHED = " <unfinished ...>"
_RESUMED = re.compile(r"^(?P<pid>\d+)\s+<\.\.\. \w+ resumed>(?P<rest>.*)$")
# `<pid> clone(...) = <new pid>`, `<pid> clone3(...) = <new tid>` or their `<... resumed>` tails.
_SPAWNED = re.compile(r"^(?P<pid>\d+)\s+(?:<\.\.\. )?(?:clone3?|v?fork)\b.*=\s+(?P<new>\d+)\s*$")


def joined(lines: list[str]) -> list[str]:
    """Each interrupted call as one line, where it completed: its start (the flags: a write is
    not a read) joined to its resumed tail (the result and the path). strace interrupts a
    call's line whenever another traced process's call comes between its start and its end."""
    started: dict[str, str] = {}
    calls = []
    for line in lines:
        if line.endswith(_UNFINISHED):
            started[line.partition(" ")[0]] = line.removesuffix(_UNFINISHED)
            continue
        resumed = _RESUMED.match(line)
        if resumed is not None and resumed["pid"] in started:
            line = started.pop(resumed["pid"]) + resumed["rest"]
        calls.append(line)
    return calls


def tree_lines(lines: list[str], root: int) -> list[str]:
    """The lines of `root` and of every process and thread it started, directly or not.

    The tree is built from all the spawn lines first: strace may print a new thread's calls
    before the `<... clone resumed> = <tid>` line of the call that made it. A pid of the tree
    that ended and was given to an unrelated process before the job's end (the kernel hands
    pids out in turn, so only after all others) would add that process's opens: a leak the
    job did not commit can be reported, none that it did can be missed."""
    children: dict[int, list[int]] = {}
    for line in lines:
        spawned = _SPAWNED.match(line)
        if spawned is not None:
            children.setdefault(int(spawned["pid"]), []).append(int(spawned["new"]))
    tree, todo = set(), [root]
    while todo:
        pid = todo.pop()
        if pid not in tree:
            tree.add(pid)
            todo.extend(children.get(pid, ()))
    return [line for line in lines if _pid(line) in tree]


def _pid(line: str) -> int | None:
    head = line.partition(" ")[0]
    return int(head) if head.isdigit() else None
