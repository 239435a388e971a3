"""A stopped job's kept units: exact round trips, an identity that only the same job shares,
unreadable units recomputed (not trusted), and the folder gone once the job succeeds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from arcbench.infra.resume import Resume, identity


def test_units_round_trip_bit_for_bit(tmp_path: Path) -> None:
    resume = Resume(tmp_path / "job")
    arrays = {"x": np.random.default_rng(0).normal(size=(3, 4)), "n": np.asarray(7)}
    assert resume.load("u1") is None and resume.kept() == 0
    resume.save("u1", arrays)
    kept = resume.load("u1")
    assert kept is not None and resume.kept() == 1
    assert kept["x"].tobytes() == arrays["x"].tobytes() and int(kept["n"]) == 7
    resume.clear()
    assert not (tmp_path / "job").exists() and resume.load("u1") is None


def test_an_unreadable_unit_is_computed_again(tmp_path: Path, capsys) -> None:
    resume = Resume(tmp_path / "job")
    resume.save("u1", {"x": np.zeros(2)})
    (tmp_path / "job" / "u1.npz").write_bytes(b"not a zip")
    assert resume.load("u1") is None
    assert "u1.npz is unreadable" in capsys.readouterr().out


def test_unit_names_are_plain_file_names(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="expected a plain file name"):
        Resume(tmp_path).save("../elsewhere", {"x": np.zeros(1)})


def test_only_the_same_job_shares_an_identity(tmp_path: Path) -> None:
    model = tmp_path / "model.pth"
    model.write_bytes(b"weights")
    args = ("masking_episodes", {"env": "wall"}, {"code": "abc", "episodes": 4}, [str(model)])
    same = identity(*args)
    assert identity(*args) == same
    assert identity(args[0], {"env": "pusht"}, *args[2:]) != same
    assert identity(*args[:2], {"code": "abd", "episodes": 4}, args[3]) != same
    model.write_bytes(b"retrained")  # same path, other bytes
    assert identity(*args) != same
