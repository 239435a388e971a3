"""The leakage audit: policy checks on records, and mutation tests with real traced jobs.

The mutation tests run a scorer job in a child process under the real tracing (strace), as a
rule's script runs: one that reads held-out costs with `pyarrow.parquet.read_table` on the
results path, one through the store's object path, and a clean one. Only the clean one passes.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from arcbench.audit.leakage import Audited, LeakDetected, audit, describe
from arcbench.formats import tables
from arcbench.infra.job import Job
from arcbench.infra.records import Records
from arcbench.infra.store import Store

COSTS = "results/candidates/pusht/test/costs.parquet"
ANCHORS = "results/candidates/pusht/test/anchors.parquet"
OUT = "results/scores/pusht/test/local/official_l2.parquet"

SCORER = """
import pyarrow.parquet as pq
from types import SimpleNamespace
from arcbench.infra.job import job
from arcbench.infra.store import Store


class Named(list):
    def __init__(self, **named):
        super().__init__(named.values())
        self._named = named

    def items(self):
        return self._named.items()

    def get(self, key, default=None):
        return self._named.get(key, default)


smk = SimpleNamespace(
    rule="score",
    wildcards=Named(env="pusht", split="test", model="local"),
    input=Named(anchors="{anchors}"),
    output=Named(scores="{out}"),
    params=Named(code="test", trace=True),
    threads=1,
    log=["logs/score.log"],
    config={{"store": "{store}"}},
)
with job(smk) as j:
    pq.read_table("{anchors}")
    {leak}
    j.write_bytes("{out}", b"scores")
"""


def _pool(work: Path) -> Store:
    """A pool's anchors and costs in `work`, each written by a recorded job."""
    store = Store(work / "store")
    anchors = tables.to_bytes(
        "anchors",
        {"env": ["pusht"], "split": ["test"], "seed": [0], "anchor_id": [0], "start": [[0.0]],
         "goal": [[1.0]]},
    )  # fmt: skip
    costs = tables.to_bytes(
        "costs",
        {"anchor_id": [0], "cand_id": [0], "terminal": [[0.5]], "true_cost": [0.5],
         "success": [False], "useful": [True]},
    )  # fmt: skip
    for rule, path, data in (
        ("candidate_pool", ANCHORS, anchors),
        ("candidate_costs", COSTS, costs),
    ):
        j = Job(rule, {"env": "pusht", "split": "test"}, [], [path], {}, 1, store)
        j.write_bytes(path, data)
        j.finish()
    return store


def _run_scorer(work: Path, store: Store, leak: str) -> Audited:
    script = work / ".snakemake" / "scripts" / "scorer.py"  # where Snakemake puts a rule's script
    script.parent.mkdir(parents=True, exist_ok=True)
    script.write_text(
        SCORER.format(anchors=ANCHORS, out=OUT, store=store.root, leak=leak or "pass")
    )
    proc = subprocess.run(
        [sys.executable, str(script)], cwd=work, capture_output=True, text=True, check=False
    )
    assert proc.returncode == 0, proc.stderr + (work / "logs" / "score.log").read_text()
    rec_sha, record = Records(store).producer(OUT)
    return Audited(OUT, rec_sha, record, "deployable")


@pytest.fixture
def work(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _records(work: Path) -> Records:
    return Records(Store(work / "store"))


def test_clean_scorer_passes_and_its_opens_are_recorded(work: Path) -> None:
    item = _run_scorer(work, _pool(work), leak="")
    opened = item.record["opened"]
    assert [(e["artifact"], e["role"]) for e in opened] == [(ANCHORS, "anchors")]
    recognised = item.record["opened_recognised"]
    assert recognised["system"] > 10 and recognised["code"] >= 1  # the interpreter, the package
    report = audit([item], _records(work))
    assert report["ok"] and report["leaks"] == [] and report["checked_jobs"] == 1


def test_mutation_read_table_on_the_results_path_is_caught(work: Path) -> None:
    item = _run_scorer(work, _pool(work), leak=f'pq.read_table("{COSTS}")')
    report = audit([item], _records(work))
    assert not report["ok"]
    [leak] = report["leaks"]
    assert (leak["check"], leak["file"], leak["role"], leak["split"]) == (
        "dynamic",
        COSTS,
        "costs",
        "test",
    )
    assert "job score[env=pusht,model=local,split=test] read " + COSTS in describe(report["leaks"])


def test_mutation_read_through_the_store_object_path_is_caught(work: Path) -> None:
    store = _pool(work)
    leak = (
        f'store = Store("{store.root}")\n'
        f"    from arcbench.infra.store import sha256_file\n"
        f'    pq.read_table(store.object_path(sha256_file("{COSTS}")))'
    )
    item = _run_scorer(work, store, leak=textwrap.dedent(leak))
    leaks = audit([item], _records(work))["leaks"]
    via_store = [v for v in leaks if v["file"].startswith("store:objects/")]
    assert via_store and via_store[0]["artifact"] == COSTS and via_store[0]["role"] == "costs"
    assert f"(= {COSTS})" in describe(via_store)


def test_declared_costs_input_is_a_static_leak(work: Path) -> None:
    record = {
        "rule": "score",
        "wildcards": {"env": "wall"},
        "inputs": [{"path": "results/candidates/wall/test/costs.parquet"}],
        "opened": [],
    }
    [leak] = audit([Audited(OUT, "r" * 64, record, "deployable")], _records(work))["leaks"]
    assert leak["check"] == "static" and leak["role"] == "costs"


def test_probe_may_read_train_and_val_costs_only(work: Path) -> None:
    def record(split: str) -> dict:
        path = f"results/candidates/wall/{split}/costs.parquet"
        return {"rule": "probe_select", "wildcards": {"env": "wall"}, "opened": [],
                "inputs": [{"path": path}]}  # fmt: skip

    records = _records(work)
    assert audit(
        [Audited("a", "1", record("train"), None), Audited("b", "2", record("val"), None)],
        records,
    )["ok"]
    assert not audit([Audited("c", "3", record("test"), None)], records)["ok"]


@pytest.mark.parametrize("rule", ["gap_probe", "gap_episodes"])
def test_the_closed_loop_gaps_probe_jobs_may_read_train_costs_only(work: Path, rule: str) -> None:
    def record(split: str) -> dict:
        path = f"results/candidates/pointmaze/{split}/costs.parquet"
        return {"rule": rule, "wildcards": {"env": "pointmaze"}, "opened": [],
                "inputs": [{"path": path}]}  # fmt: skip

    records = _records(work)
    assert audit([Audited("a", "1", record("train"), None)], records)["ok"]
    for i, split in enumerate(("val", "test")):
        [leak] = audit([Audited("b", str(i), record(split), None)], records)["leaks"]
        assert leak["role"] == "costs" and leak["split"] == split


def test_untraced_or_unknown_jobs_are_failures_not_passes(work: Path) -> None:
    record = {"rule": "score", "wildcards": {}, "inputs": []}
    records = _records(work)
    with pytest.raises(LeakDetected, match="no OS-level trace"):
        audit([Audited(OUT, "1" * 64, record, "deployable")], records)
    unknown = {**record, "rule": "train_predictor", "opened": []}
    with pytest.raises(LeakDetected, match="no leakage policy"):
        audit([Audited(OUT, "2" * 64, unknown, None)], records)
    with pytest.raises(LeakDetected, match="oracle"):
        audit([Audited(OUT, "3" * 64, record, "oracle")], records)


@pytest.mark.parametrize("where", ["results/notes/pusht_costs.parquet", "TMP"])
def test_mutation_a_renamed_copy_of_held_out_costs_is_caught(
    work: Path, where: str, tmp_path_factory: pytest.TempPathFactory
) -> None:
    """Caught twice: by content (its bytes are the costs') and by the allow-list (the file has
    no role the score rule may read)."""
    store = _pool(work)
    copy = (
        tmp_path_factory.mktemp("elsewhere", numbered=True) / "x.bin"
        if where == "TMP"
        else work / where
    )
    copy.parent.mkdir(parents=True, exist_ok=True)
    copy.write_bytes((work / COSTS).read_bytes())
    item = _run_scorer(work, store, leak=f'pq.read_table("{copy}")')
    report = audit([item], _records(work))
    checks = {(v["check"], v["role"]) for v in report["leaks"]}
    assert ("content", "costs") in checks and (
        "allow-list",
        "temp" if where == "TMP" else "other",
    ) in checks
    assert f"via {COSTS}" in describe(report["leaks"])


def test_mutation_a_helper_rule_that_converts_costs_to_csv_is_caught(work: Path) -> None:
    """The CSV's bytes are not the costs', but its lineage is: the taint names the path."""
    store = _pool(work)
    helper = Job(
        "costs_to_csv", {"env": "pusht"}, [COSTS], ["results/helper/costs.csv"], {}, 1, store
    )
    helper.write_bytes("results/helper/costs.csv", b"anchor_id,cand_id,true_cost\n0,0,0.5\n")
    helper.finish()
    item = _run_scorer(work, store, leak='open("results/helper/costs.csv").read()')
    leaks = audit([item], _records(work))["leaks"]
    [taint] = [v for v in leaks if v["check"] == "lineage"]
    assert taint["file"] == "results/helper/costs.csv" and taint["split"] == "test"
    assert taint["via"] == ["results/helper/costs.csv (rule costs_to_csv)", COSTS]
    assert "via results/helper/costs.csv (rule costs_to_csv) <- " + COSTS in describe([taint])


def test_mutation_a_subprocess_that_reads_costs_is_caught(work: Path) -> None:
    leak = (
        "import subprocess, sys\n"
        f"    subprocess.run([sys.executable, '-c', 'open(\"{COSTS}\", \"rb\").read()'], check=True)"
    )
    item = _run_scorer(work, _pool(work), leak=leak)
    [leak_found] = [v for v in audit([item], _records(work))["leaks"] if v["check"] == "dynamic"]
    assert leak_found["file"] == COSTS and leak_found["split"] == "test"
