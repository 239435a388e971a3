"""`results/bench/bench.json` (bench/record.py): each entry point's section with its host,
commit and ratios."""

from __future__ import annotations

import json
from pathlib import Path

from bench import record
from bench.__main__ import goal_of


def test_sections_carry_host_commit_ratios_and_goals(tmp_path: Path) -> None:
    path = tmp_path / "results/bench/bench.json"
    main = [
        ("lewm plan vs stand-in plan", "plans/s", 30.0, 2.0, ""),  # goal >= 10: met
        ("store put", "MB/s", 50.0, 100.0, "vs cp"),  # goal >= 0.8: missed
        ("batching speed-up", "x", 3.0, 1.0, ""),  # no goal: a measurement
    ]
    record.save("main", main, goal_of, path)
    record.save("peer", [("CEM plans", "plans/s", 4.0, 2.0, "")], goal_of, path)
    data = json.loads(path.read_text())
    assert set(data) == {"main", "peer"}  # a second entry point keeps the first's section
    rows = {r["benchmark"]: r for r in data["main"]["rows"]}
    assert rows["lewm plan vs stand-in plan"]["ratio"] == 15.0
    assert (
        rows["lewm plan vs stand-in plan"]["goal"],
        rows["lewm plan vs stand-in plan"]["met"],
    ) == (10.0, True)
    assert (rows["store put"]["ratio"], rows["store put"]["met"]) == (0.5, False)
    assert rows["batching speed-up"]["goal"] is None and rows["batching speed-up"]["met"] is None
    host = data["main"]["host"]
    assert host["cpu_count"] >= 1 and host["torch_threads"] >= 1 and host["cpu_model"]
    assert set(data["main"]["commit"]) == {"head", "dirty"}
