"""Code fingerprints follow imports transitively and ignore infrastructure modules."""

from __future__ import annotations

from pathlib import Path

import pytest

from arcbench.infra import fingerprint as fp


@pytest.fixture
def fake_package(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A throw-away `arcbench` package: the fingerprint code reads sources, never imports them."""
    pkg = tmp_path / "arcbench"
    for sub in ("envs", "audit", "infra"):
        (pkg / sub).mkdir(parents=True)
        (pkg / sub / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "envs" / "wall.py").write_text(
        "from . import base\nfrom ..audit.metrics import regret\n"
    )
    (pkg / "envs" / "base.py").write_text("import numpy\n")
    (pkg / "audit" / "metrics.py").write_text(
        "def regret():\n    from arcbench.audit import stats\n"
    )
    (pkg / "audit" / "stats.py").write_text("")
    (pkg / "infra" / "store.py").write_text("from arcbench.audit import unused\n")
    (pkg / "audit" / "unused.py").write_text("")
    monkeypatch.setattr(fp, "PACKAGE_DIR", pkg)
    _forget()
    yield pkg
    _forget()


def _forget() -> None:
    """A fresh process: the fingerprint caches what it parsed, as one Snakemake run may."""
    for cached in (fp.code_fingerprint, fp.module_file, fp._imported_modules):
        cached.cache_clear()


def _script(tmp_path: Path, body: str) -> str:
    path = tmp_path / "script.py"
    path.write_text(body)
    return str(path)


def test_closure_follows_absolute_relative_and_nested_imports(
    tmp_path: Path, fake_package: Path
) -> None:
    script = _script(tmp_path, "from arcbench.envs import wall\nimport arcbench.infra.store\n")
    assert fp.imported_closure(script) == [
        "arcbench",
        "arcbench.audit",
        "arcbench.audit.metrics",
        "arcbench.audit.stats",
        "arcbench.envs",
        "arcbench.envs.base",
        "arcbench.envs.wall",
        "arcbench.infra",
        "arcbench.infra.store",
    ]  # not arcbench.audit.unused: the walk does not follow what infrastructure imports


def test_fingerprint_changes_with_imported_code_only(tmp_path: Path, fake_package: Path) -> None:
    script = _script(tmp_path, "from arcbench.envs import wall\nimport arcbench.infra.store\n")

    def fresh() -> str:
        _forget()
        return fp.code_fingerprint(script)

    base = fresh()
    assert fresh() == base  # deterministic
    (fake_package / "audit" / "unused.py").write_text("x = 1\n")
    assert fresh() == base  # imported by infrastructure only
    (fake_package / "infra" / "store.py").write_text("x = 1\n")
    assert fresh() == base  # infrastructure, by the package rule
    (fake_package / "audit" / "stats.py").write_text("x = 1\n")
    changed = fresh()
    assert changed != base  # imported transitively, inside a function
    Path(script).write_text(Path(script).read_text() + "# comment\n")
    assert fresh() != changed  # the script itself


def test_real_fetch_script_closure() -> None:
    script = Path(__file__).resolve().parents[2] / "workflow" / "scripts" / "fetch_checkpoint.py"
    closure = fp.imported_closure(script)
    assert {"arcbench.infra.fetch", "arcbench.infra.job"} <= set(closure)
    assert all(fp.is_infrastructure(n) for n in closure if n.startswith("arcbench.infra"))
    # The walk stops at infrastructure: what the job and tracing import serves the record.
    assert "arcbench.layout" not in closure and "arcbench.infra.tracing" not in closure


def test_score_script_closure_has_the_computation() -> None:
    script = Path(__file__).resolve().parents[2] / "workflow" / "scripts" / "score.py"
    closure = set(fp.imported_closure(script))
    assert {
        "arcbench.models.scorers",
        "arcbench.models.objectives",
        "arcbench.models.rollout",
    } <= closure
    assert "arcbench.layout" not in closure
