"""The job context used by rule scripts: atomic outputs, the run record, failure clean-up, the
JSON writer."""

from __future__ import annotations

import ast
import hashlib
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from arcbench.infra import tracing
from arcbench.infra.errors import ArcbenchError
from arcbench.infra.job import Job, job, trace_before_imports
from arcbench.infra.records import Records
from arcbench.infra.store import Store, sha256_file


class _Named(list):
    """The shape of Snakemake's Namedlist: a list that also has .items()."""

    def __init__(self, **named: object) -> None:
        super().__init__(named.values())
        self._named = named

    def items(self):
        return self._named.items()


def _smk(tmp_path: Path, fail: bool = False) -> SimpleNamespace:
    return SimpleNamespace(
        rule="demo",
        wildcards=_Named(env="wall"),
        input=["in.txt"],
        output=["results/out.bin"],
        params=_Named(code="abc", n=3),
        threads=1,
        log=["logs/demo.log"],
        config={"store": str(tmp_path / "store")},
    )


def test_job_context_records_everything(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("input")
    with job(_smk(tmp_path)) as j:
        print("hello from the job")
        j.write_bytes("results/out.bin", b"output")
    assert "hello from the job" in Path("logs/demo.log").read_text()
    store = Store(tmp_path / "store")
    [(rec_sha, record)] = Records(store).producers(sha256_file("results/out.bin"))
    assert record["rule"] == "demo" and record["wildcards"] == {"env": "wall"}
    assert record["params"] == {"code": "abc", "n": 3} and record["code"] == "abc"
    assert record["inputs"] == [{"path": "in.txt", "sha256": sha256_file("in.txt"), "size": 5}]
    assert record["outputs"][0]["sha256"] == sha256_file("results/out.bin")
    assert record["threads"] == 1 and record["packages"]["numpy"]
    for key in ("git", "python", "environment_lock_sha256", "platform", "start", "end"):
        assert key in record
    assert store.has(record["outputs"][0]["sha256"])
    assert dict(Records(store).latest()) == {rec_sha: record}


def test_the_record_names_the_slurm_job_it_ran_in(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("input")
    with job(_smk(tmp_path)) as j:
        j.write_bytes("results/out.bin", b"local")
    monkeypatch.setenv("SLURM_JOB_ID", "4242")
    with job(_smk(tmp_path)) as j:
        j.write_bytes("results/out.bin", b"on the cluster")
    records = Records(Store(tmp_path / "store"))
    [(_, cluster)] = records.producers(sha256_file("results/out.bin"))
    assert cluster["host"]["slurm_job"] == "4242" and cluster["host"]["node"]
    [(_, local)] = records.producers(hashlib.sha256(b"local").hexdigest())
    assert local["host"]["slurm_job"] is None


def test_failed_job_leaves_no_output_and_no_record(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("input")
    with pytest.raises(RuntimeError), job(_smk(tmp_path)) as j:
        j.write_bytes("results/out.bin", b"partial work")
        raise RuntimeError("boom")
    assert not Path("results/out.bin").exists()
    assert list(Records(Store(tmp_path / "store")).latest()) == []
    assert "RuntimeError: boom" in Path("logs/demo.log").read_text()


def test_undeclared_or_missing_outputs_are_errors(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    j = Job("demo", {}, [], ["results/a"], {}, 1, Store(tmp_path / "store"))
    with pytest.raises(ArcbenchError, match="not a declared output"):
        j.write_bytes("results/other", b"x")
    with pytest.raises(ArcbenchError, match="declared output results/a was not written"):
        j.finish()


def test_write_json_is_sorted_indented_and_declared(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    j = Job("make_a", {}, [], ["a.json"], {}, 1, Store(tmp_path / "store"))
    j.write_json("a.json", {"b": 1.5, "a": [1, 2]})
    assert Path("a.json").read_text() == '{\n  "a": [\n    1,\n    2\n  ],\n  "b": 1.5\n}\n'
    assert not any(j.store.iter_objects())  # stored when the job finishes, not before
    (out,) = j.finish()["outputs"]
    assert j.store.read_bytes(out["sha256"]) == Path("a.json").read_bytes()
    with pytest.raises(ArcbenchError, match="not a declared output"):
        j.write_json("other.json", {})


def test_a_failed_traced_job_leaves_no_trace_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The strace output of a job that fails is removed like its outputs (it used to stay in
    the temp dir)."""
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("x")
    trace = tmp_path / "arcbench-job.strace"
    trace.write_text("12 openat(...)\n")
    monkeypatch.setenv("ARCBENCH_TRACE", str(trace))  # as if re-executed under strace
    with pytest.raises(RuntimeError), job(_smk(tmp_path)):
        raise RuntimeError("the body failed")
    assert not trace.exists()


def test_numerics_use_the_configured_threads_not_the_cores_given(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("x")
    smk = _smk(tmp_path)
    smk.params = _Named(code="abc", threads=2)  # config threads 2; Snakemake gave 1 core
    with job(smk) as j:
        j.write_bytes("results/out.bin", b"x")
        assert j.threads == 2
    assert "2 threads (config) on 1 core(s)" in Path("logs/demo.log").read_text()


def test_only_a_traced_rule_re_executes_before_its_imports(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[str] = []
    monkeypatch.setattr(tracing, "ensure_traced", lambda: calls.append("traced"))
    trace_before_imports(SimpleNamespace(params=_Named(trace=True)))
    trace_before_imports(SimpleNamespace(params=_Named(code="abc")))
    assert calls == ["traced"]


WORKFLOW = Path(__file__).resolve().parents[2] / "workflow"


def _traced_scripts() -> set[str]:
    """The scripts of the rules that declare the param `trace=True` (a `use rule` inherits
    its parent's script, which is listed by the parent)."""
    scripts = set()
    for rules in (WORKFLOW / "rules").glob("*.smk"):
        for block in re.split(r"\n(?=(?:use )?rule )", rules.read_text()):
            script = re.search(r'script:\s*"\.\./scripts/([^"]+)"', block)
            if "trace=True" in block and script:
                scripts.add(script.group(1))
    return scripts


def test_traced_scripts_re_execute_before_their_imports() -> None:
    """Every traced rule's script calls `trace_before_imports(snakemake)` before it imports
    anything but the job module, so nothing heavy is imported by the untraced first pass."""
    scripts = _traced_scripts()
    assert {"score.py", "closed_loop_episodes.py", "probe_features.py"} <= scripts
    for name in sorted(scripts):
        body = ast.parse((WORKFLOW / "scripts" / name).read_text()).body[1:]  # after the doc
        first, call = body[0], body[1]
        assert isinstance(first, ast.ImportFrom) and first.module == "arcbench.infra.job", name
        assert ast.unparse(call) == "trace_before_imports(snakemake)", name


def test_kept_units_outlive_a_failed_job_and_go_when_it_succeeds(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("in.txt").write_text("input")
    with pytest.raises(RuntimeError, match="stopped"), job(_smk(tmp_path)) as j:
        j.resume().save("episode0", {"x": np.arange(3)})
        raise RuntimeError("stopped")
    folder = j.resume().folder
    assert folder.parent == tmp_path / "store" / "resume" and (folder / "episode0.npz").is_file()
    with job(_smk(tmp_path)) as j:
        assert j.resume().folder == folder and j.resume().load("episode0") is not None
        j.write_bytes("results/out.bin", b"output")
    assert not folder.exists()


def test_every_torch_job_of_the_smoke_build_ran_deterministic(smoke) -> None:
    """Deterministic algorithms are on inside the jobs themselves (the run record says so for
    each job that imported torch), not only where a test calls `configure_torch`."""
    records = Records(Store(smoke.store))
    seen = {}
    for _, record in records.latest():
        if record.get("torch") is not None:
            seen[(record["rule"], tuple(sorted(record["wildcards"].items())))] = record["torch"]
    rules = {rule for rule, _ in seen}
    assert {"train_encoder", "train_predictor", "train_lewm", "score", "masking_episodes"} <= rules
    undetermined = [key for key, state in seen.items() if not state["deterministic"]]
    assert not undetermined, undetermined[:5]
    assert all(state["threads"] >= 1 for state in seen.values())


def test_untraced_scripts_delegate_before_their_imports() -> None:
    """Every other script hands its job to the job server first (`delegate(snakemake)`), before
    it imports anything but the server's module: what it would import here is what the
    server's fork saves (arcbench.infra.jobserver)."""
    traced = _traced_scripts()
    untraced = sorted(p.name for p in (WORKFLOW / "scripts").glob("*.py") if p.name not in traced)
    assert {"dataset.py", "train_predictor.py", "summary.py"} <= set(untraced)
    for name in untraced:
        body = ast.parse((WORKFLOW / "scripts" / name).read_text()).body[1:]  # after the doc
        first, call = body[0], body[1]
        assert isinstance(first, ast.ImportFrom), name
        assert first.module == "arcbench.infra.jobserver", name
        assert ast.unparse(call) == "delegate(snakemake)", name


def test_the_smoke_build_ran_its_jobs_in_the_job_servers(smoke) -> None:
    """The smoke build runs with config `job_server: true`: every job was forked by a server,
    the traced ones by the server under strace (their records list what they opened); the
    servers preload torch for every job, and a record says how torch ran only for the jobs
    that used it."""
    latest = [record for _, record in Records(Store(smoke.store)).latest()]
    assert [r["rule"] for r in latest if not r["process"]["job_server"]] == []
    traced = {r["rule"] for r in latest if "opened" in r}
    assert {"score", "masking_episodes", "probe_features"} <= traced
    torchless = [r for r in latest if r["rule"] in ("candidate_pool", "candidate_costs", "summary")]
    assert torchless and all(r["torch"] is None for r in torchless)
    for log in ("job_server.log", "job_server_traced.log"):
        assert "job " in (smoke.workdir / "logs" / log).read_text()
