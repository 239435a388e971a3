"""Packaging and set-up, as a new user meets them: `pip install .` of the checkout in a fresh
venv gives a working package (its declared dependencies resolve beside the locked CPU torch,
installed first so that nothing pulls a CUDA build), and a failed install during `make venv`
stops set-up with pip's own error and leaves no stamp."""

from __future__ import annotations

import os
import pkgutil
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGE = ("pyproject.toml", "README.md", "LICENSE", "src")


def _copy(dest: Path, parts: tuple[str, ...]) -> Path:
    """A scratch copy of `parts` of the checkout (no venv, build outputs or egg-info)."""
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", "build")
    for part in parts:
        src = REPO / part
        if src.is_dir():
            shutil.copytree(src, dest / part, ignore=ignore)
        else:
            dest.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / part)
    return dest


def _run(*cmd: str | Path, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    return subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True)


def _base_python() -> str:
    """The interpreter the venvs are made from (the one `make venv` uses)."""
    return getattr(sys, "_base_executable", sys.executable)


# Installing every dependency into a fresh venv is minutes of CPU: run beside the smoke build it
# delays every smoke test, after it it fills the core the serial smoke tests leave idle.
@pytest.mark.after_smoke_build
def test_pip_install_of_the_checkout_gives_a_working_package(tmp_path: Path) -> None:
    source = _copy(tmp_path / "checkout", PACKAGE)
    venv = tmp_path / "venv"
    assert _run(_base_python(), "-m", "venv", venv).returncode == 0
    pip = venv / "bin" / "pip"
    torch_pin = next(
        line for line in (REPO / "environment.lock").read_text().splitlines()
        if line.startswith("torch==")
    )  # fmt: skip
    # --no-compile: pip's bytecode pass over every dependency (torch's thousands of modules) is
    # much of the install's CPU and no part of what is tested (a module that does not compile
    # does not fail an install either: pip only warns).
    done = _run(pip, "install", "--quiet", "--no-compile", "--no-deps", torch_pin)
    assert done.returncode == 0, done.stderr
    done = _run(pip, "install", "--quiet", "--no-compile", source)
    assert done.returncode == 0, done.stderr
    python = venv / "bin" / "python"
    modules = sorted(
        m.name for m in pkgutil.walk_packages([str(REPO / "src" / "arcbench")], "arcbench.")
        if m.ispkg
    )  # fmt: skip
    check = (
        "import importlib, torch; "
        f"[importlib.import_module(m) for m in {modules!r}]; "
        "assert torch.version.cuda is None, torch.version.cuda; print(torch.__version__)"
    )
    done = _run(python, "-c", check, cwd=tmp_path)  # never the checkout's src on the path
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == torch_pin.split("==")[1] + "+cpu"
    cli = _run(venv / "bin" / "arcbench", "--help", cwd=tmp_path)
    assert cli.returncode == 0 and "prov" in cli.stdout and "timings" in cli.stdout
    listed = _run(pip, "list", "--format=freeze").stdout.lower()
    assert "nvidia" not in listed and "arcbench==" in listed


@pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")
def test_a_failed_install_stops_set_up_and_leaves_no_stamp(tmp_path: Path) -> None:
    scratch = _copy(tmp_path / "repo", ("Makefile", *PACKAGE))
    (scratch / "environment.lock").write_text("arcbench-no-such-package==0.0.0\n")
    done = _run("make", "venv", f"PYTHON={_base_python()}", cwd=scratch)
    assert done.returncode != 0
    assert "arcbench-no-such-package" in done.stderr  # pip's own error, not swallowed
    assert "no matching distribution" in done.stderr.lower()
    assert (scratch / ".venv").is_dir() and not (scratch / ".venv" / ".installed").exists()
