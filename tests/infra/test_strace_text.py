"""strace's text output: interrupted calls joined, one process tree's lines kept."""

from __future__ import annotations

from arcbench.infra.strace_text import joined, tree_lines

INTERRUPTED = [
    '7 openat(AT_FDCWD</w>, "log", O_WRONLY|O_APPEND <unfinished ...>',
    '8 openat(AT_FDCWD</w>, "a", O_RDONLY) = 3</w/a>',
    "8 +++ exited with 0 +++",
    "7 <... openat resumed>) = 4</w/log>",
    "9 <... openat resumed>) = 5</w/b>",  # its start is before the part read: kept as it is
]


def test_an_interrupted_call_is_one_line_where_it_completed() -> None:
    assert joined(INTERRUPTED) == [
        '8 openat(AT_FDCWD</w>, "a", O_RDONLY) = 3</w/a>',
        "8 +++ exited with 0 +++",
        '7 openat(AT_FDCWD</w>, "log", O_WRONLY|O_APPEND) = 4</w/log>',
        "9 <... openat resumed>) = 5</w/b>",
    ]


SPAWNS = [
    "1 clone(child_stack=NULL, flags=SIGCHLD) = 2",
    '3 openat(AT_FDCWD</w>, "x", O_RDONLY) = 3</w/x>',  # a thread of 2, before its spawn line
    "2 clone3({flags=CLONE_VM|CLONE_THREAD}, 88) = 3",
    "1 clone(child_stack=NULL, flags=SIGCHLD) = 4",
    "3 vfork() = 5",
    '5 openat(AT_FDCWD</w>, "y", O_RDONLY) = 3</w/y>',
    '4 openat(AT_FDCWD</w>, "z", O_RDONLY) = 3</w/z>',
    "2 clone(child_stack=NULL, flags=SIGCHLD) = -1 EAGAIN (Resource temporarily unavailable)",
]


def test_a_tree_is_its_root_and_everything_it_started() -> None:
    assert tree_lines(SPAWNS, 2) == [SPAWNS[i] for i in (1, 2, 4, 5, 7)]
    assert tree_lines(SPAWNS, 4) == [SPAWNS[6]]
