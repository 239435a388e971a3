"""The `arcbench` command: store maintenance, lineage inspection and auditing your own scores.

Exit codes: 0 success, 1 a check failed (e.g. corrupt objects found), 2 bad input (a path that
is not an artifact, a malformed config).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from arcbench import __version__
from arcbench.cli_options import checked_env, common_options, resolved_config, resolved_store
from arcbench.infra.environment import REPO_ROOT
from arcbench.infra.errors import ArcbenchError
from arcbench.infra.gc import gc
from arcbench.infra.lineage import format_dot, format_tree, lineage
from arcbench.infra.records import Records
from arcbench.infra.verify import verify_live


def cmd_put(args: argparse.Namespace) -> int:
    store = resolved_store(args)
    for path in args.files:
        print(f"{store.put_file(path)}  {path}")
    return 0


def cmd_verify(args: argparse.Namespace) -> int:
    store = resolved_store(args)
    report = verify_live(store)
    for name, actual, moved in report.objects.corrupt:
        print(f"CORRUPT {name}: bytes hash to {actual}; moved to {moved}", file=sys.stderr)
    for path in report.restored:
        print(f"RESTORED {path}: its store object was gone; re-put from the intact results file")
    for path in report.missing:
        print(f"MISSING {path}: no intact copy in the store or results/", file=sys.stderr)
    for path, aside in report.moved:
        print(f"MOVED {path} -> {aside}: the next workflow run rebuilds it", file=sys.stderr)
    print(
        f"checked {report.objects.checked} object(s) in {store.root}: "
        f"{len(report.objects.corrupt)} corrupt, {len(report.restored)} restored, "
        f"{len(report.missing)} missing"
    )
    return 0 if report.ok else 1


def cmd_gc(args: argparse.Namespace) -> int:
    store = resolved_store(args)
    doomed = gc(store, [Path(r) for r in args.roots], dry_run=not args.yes)
    verb = "removed" if args.yes else "would remove"
    for name in doomed:
        print(f"{verb} {name}")
    print(f"{verb} {len(doomed)} object(s){'' if args.yes else ' (dry run; pass --yes to delete)'}")
    return 0


def cmd_ls(args: argparse.Namespace) -> int:
    store = resolved_store(args)
    names: dict[str, set[str]] = {}
    for rec_sha, record in Records(store).latest():
        wildcards = " ".join(f"{k}={v}" for k, v in record["wildcards"].items())
        names.setdefault(rec_sha, set()).add(f"run record of {record['rule']} [{wildcards}]")
        for out in record["outputs"]:
            names.setdefault(out["sha256"], set()).add(f"{out['path']} ({record['rule']})")
    for sha in store.iter_objects():
        size = store.object_path(sha).stat().st_size
        label = ", ".join(sorted(names.get(sha, set()))) or "-"
        print(f"{sha}  {size:>12}  {label}")
    return 0


def cmd_prov(args: argparse.Namespace) -> int:
    tree = lineage(resolved_store(args), args.path)
    if args.json:
        print(json.dumps(tree, indent=2, sort_keys=True))
    elif args.dot:
        print(format_dot(tree))
    else:
        print(format_tree(tree))
    return 0


def cmd_lock_issue(args: argparse.Namespace) -> int:
    from arcbench.infra.config import load_config
    from arcbench.pools import locks
    from arcbench.pools.candidates import env_settings, make_pool, spec_from_config

    config = load_config(
        [args.config, *args.configfile], REPO_ROOT / "workflow" / "schemas" / "config.schema.yaml"
    )
    if args.scale:
        config["scale"] = args.scale
    pools = config["scales"][config["scale"]]["pools"]
    checked_env(args.env, list(pools), args, f"the pools of scale {config['scale']}")
    spec = spec_from_config(config, args.env, locks.LOCKED_SPLIT)
    anchors, candidates = make_pool(spec, config["seed"], env_settings(config, args.env))
    path = locks.issue(
        args.locks or config["locks"], config["scale"], args.env, anchors, candidates, args.reason
    )
    print(f"locked the {locks.LOCKED_SPLIT} split of {args.env} at scale {config['scale']}: {path}")
    print(path.read_text())
    return 0


def cmd_audit(args: argparse.Namespace) -> int:
    from arcbench import layout
    from arcbench.audit.summaries import anchor_metrics, summarise_anchors
    from arcbench.audit.user_scores import user_scores
    from arcbench.formats import tables
    from arcbench.infra.atomicio import atomic_write_bytes
    from arcbench.report.writers import to_csv

    config = resolved_config(args)
    if "scales" in config:
        pools = config["scales"][config.get("scale", "default")]["pools"]
        checked_env(args.env, list(pools), args, "the pools of the configured scale")
    out = Path(args.out or Path(args.scores).with_suffix(".audit.csv").name)
    if out.exists() and not args.force:
        raise ArcbenchError(f"{out}: exists; pass --force to overwrite it, or --out another file")
    pool = {
        name: layout.path(name, args.results, env=args.env, split=args.split)
        for name in ("anchors", "costs")
    }
    if not Path(pool["costs"]).is_file():
        raise ArcbenchError(
            f"{pool['costs']}: no stored pool for env '{args.env}', split '{args.split}' "
            f"(build it first: snakemake {layout.path('costs', env=args.env, split=args.split)})"
        )
    checked = user_scores(args.scores, tables.read("costs", pool["costs"]))
    for note in checked.casts:
        print(f"arcbench: note: {note}", file=sys.stderr)
    if checked.scored_anchors < checked.pool_anchors:
        print(
            f"arcbench: warning: {args.scores} scores {checked.scored_anchors} of the pool's "
            f"{checked.pool_anchors} anchors; the audit covers those only",
            file=sys.stderr,
        )
    anchors = tables.read("anchors", pool["anchors"])
    per = anchor_metrics(checked.scores, checked.costs, anchors)
    row = summarise_anchors(per, args.level, args.resamples, args.seed)
    row = {
        "scores": args.scores,
        "env": args.env,
        "split": args.split,
        "scored_anchors": checked.scored_anchors,
        "pool_anchors": checked.pool_anchors,
        **row,
    }
    atomic_write_bytes(out, to_csv([row]))
    width = max(len(k) for k in row)
    for key, value in row.items():
        shown = f"{value:.4f}" if isinstance(value, float) else value
        print(f"{key:<{width}}  {shown}")
    print(f"written: {out}")
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    """Re-execute every stored closed-loop episode of an env x model in the simulator; each
    must reproduce its stored states exactly."""
    import numpy as np

    from arcbench import layout
    from arcbench.envs.registry import make_env
    from arcbench.formats import tables
    from arcbench.planning.study import replay_stored
    from arcbench.pools.candidates import env_settings

    config = resolved_config(args)
    if args.study == "cadence":
        known = list(config["scales"][config.get("scale", "default")]["cadence"]["episodes"])
    else:  # the masking study's envs are the floors' too
        known = list(config["gap" if args.study == "gap" else "closed_loop"]["envs"])
    checked_env(args.env, known, args, f"the envs of the {args.study} study")
    where = {"env": args.env, "model": args.model, "planner": args.planner}  # planner: gap only
    names = [f"{args.study}_{name}" for name in ("episodes", "trajectories")]
    if args.study == "masking":  # under the primary objective, or the further one named
        where["objective"], primary = args.objective, args.objective is None
        names = [layout.objective_artifact(n, primary) for n in ("episodes", "trajectories")]
    elif args.study == "floor":  # the floor named by --model, on the masking study's episodes
        where.update(study="masking", baseline=args.model)
    episodes = tables.read("episodes", layout.path(names[0], args.results, **where))
    trajectories = dict(np.load(layout.path(names[1], args.results, **where)))
    env = make_env(args.env, env_settings(config, args.env))
    bad = replay_stored(env, episodes, trajectories)
    env.close()
    for line in bad:
        print(f"MISMATCH {args.env}/{args.model} {line}", file=sys.stderr)
    print(f"replayed {episodes.num_rows} episode(s) of {args.env}/{args.model}: {len(bad)} differ")
    return 1 if bad else 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="arcbench", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"arcbench {__version__}")
    parser.add_argument(
        "--store",
        help="store root (default: $ARCBENCH_STORE, config.yaml `store:`, .arcbench/store)",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    for add in (
        _store_commands,
        _prov_command,
        _lock_commands,
        _audit_command,
        _replay_command,
        _estimate_command,
        _timings_command,
    ):
        add(sub)
    return parser


def _store_commands(sub: Any) -> None:
    store = sub.add_parser("store", help="content-addressed artifact store").add_subparsers(
        dest="action", required=True
    )
    put = common_options(
        store.add_parser("put", help="put files into the store, print their sha256")
    )
    put.add_argument("files", nargs="+")
    put.set_defaults(func=cmd_put)
    common_options(
        store.add_parser("verify", help="re-hash every object; quarantine and report corrupt ones")
    ).set_defaults(func=cmd_verify)
    gcp = common_options(
        store.add_parser("gc", help="remove objects outside the lineage of the current results")
    )
    gcp.add_argument("--yes", action="store_true", help="really delete (default: dry run)")
    gcp.add_argument(
        "--roots",
        nargs="+",
        default=["results", "resources"],
        help="folders whose files are kept, with their lineage",
    )
    gcp.set_defaults(func=cmd_gc)
    common_options(
        store.add_parser("ls", help="list objects with size and the paths that produced them")
    ).set_defaults(func=cmd_ls)


def _prov_command(sub: Any) -> None:
    prov = common_options(
        sub.add_parser("prov", help="lineage of a workflow artifact back to its sources")
    )
    prov.add_argument("path")
    fmt = prov.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="the lineage tree as JSON")
    fmt.add_argument("--dot", action="store_true", help="the lineage graph as Graphviz")
    prov.set_defaults(func=cmd_prov)


def _lock_commands(sub: Any) -> None:
    lock = sub.add_parser("lock", help="locks on the held-out test split").add_subparsers(
        dest="action", required=True
    )
    issue = lock.add_parser(
        "issue", help="(re-)issue the lock of an env's test split, with a recorded reason"
    )
    issue.add_argument("--env", required=True)
    issue.add_argument("--scale", help="default: the config's scale")
    issue.add_argument(
        "--reason", required=True, help="why the lock is issued or changed (recorded in the lock)"
    )
    common_options(issue, "for the pools and `locks:`")
    issue.add_argument("--locks", help="lock folder (default: config `locks:`)")
    issue.set_defaults(func=cmd_lock_issue)


def _audit_command(sub: Any) -> None:
    aud = common_options(
        sub.add_parser(
            "audit", help="audit your own score table against a stored pool's candidates and costs"
        ),
        "for the envs of the pools",
    )
    aud.add_argument(
        "--scores", required=True, help="parquet: anchor_id, cand_id, score (lower = preferred)"
    )
    aud.add_argument("--env", required=True)
    aud.add_argument("--split", default="test")
    aud.add_argument("--results", default="results", help="the workflow's results folder")
    aud.add_argument("--out", help="CSV to write (default: <scores stem>.audit.csv here)")
    aud.add_argument("--level", type=float, default=0.95, help="bootstrap CI level")
    aud.add_argument("--resamples", type=int, default=10000, help="bootstrap resamples")
    aud.add_argument("--seed", type=int, default=0, help="bootstrap seed")
    aud.add_argument("--force", action="store_true", help="overwrite an existing --out file")
    aud.set_defaults(func=cmd_audit)


def _replay_command(sub: Any) -> None:
    rep = common_options(
        sub.add_parser("replay", help="re-execute stored closed-loop episodes in the simulator"),
        "for the envs and the simulator settings",
    )
    rep.add_argument("--env", required=True)
    rep.add_argument("--model", default="local")
    rep.add_argument(
        "--study",
        choices=("masking", "floor", "cadence", "gap"),
        default="masking",
        help="whose episodes (floor: the floor baseline --model names, e.g. zero_action)",
    )
    rep.add_argument(
        "--objective", help="a further objective of closed_loop.objective (--study masking)"
    )
    rep.add_argument("--planner", default="raw", help="the closed-loop gap's planner (--study gap)")
    rep.add_argument("--results", default="results", help="the workflow's results folder")
    rep.set_defaults(func=cmd_replay)


def cmd_estimate(args: argparse.Namespace) -> int:
    from arcbench.scale_estimate import estimate
    from arcbench.timings import measured_jobs

    config = resolved_config(args)
    if "scales" not in config:
        raise ArcbenchError(f"{args.config}: no 'scales' key (the scales' counts are needed)")
    scales = config["scales"]
    for name in (args.measured, args.scale):
        if name not in scales:
            raise ArcbenchError(
                f"{args.config}: key 'scales': expected a scale named '{name}', got {sorted(scales)}"
            )
    store = resolved_store(args)
    jobs = measured_jobs(Records(store), Path("."))
    if not jobs:
        raise ArcbenchError(f"{store.root}: no run records to estimate from (run first)")
    rows = estimate(jobs, scales[args.measured], scales[args.scale])
    print(
        f"{'rule':<28} {'jobs':>4} {args.measured + ' s':>11} {'x':>7} {args.scale + ' s':>11}"
        f" {'max_rss MB':>10}"
    )
    for r in sorted(rows, key=lambda r: -r.estimated_s):
        rss = f"{r.max_rss_mb:>10.0f}" if r.max_rss_mb is not None else f"{'-':>10}"
        print(
            f"{r.rule:<28} {r.jobs:>4} {r.measured_s:>11.1f} {r.ratio:>7.1f}"
            f" {r.estimated_s:>11.1f} {rss}"
        )
    measured, estimated = sum(r.measured_s for r in rows), sum(r.estimated_s for r in rows)
    print(
        f"{'all, one job at a time':<28} {len(jobs):>4} {measured:>11.1f} "
        f"{estimated / measured:>7.1f} {estimated:>11.1f}"
    )
    return 0


def _estimate_command(sub: Any) -> None:
    est = common_options(
        sub.add_parser(
            "estimate", help="each rule's time at another scale, from this run's records"
        ),
        "for the scales' counts and `store:`",
    )
    est.add_argument("--scale", default="paper", help="the scale to estimate")
    est.add_argument("--measured", default="default", help="the scale the records ran at")
    est.set_defaults(func=cmd_estimate)


def cmd_timings(args: argparse.Namespace) -> int:
    from arcbench.timings import format_timings, measured_jobs, rule_timings

    store = resolved_store(args)
    rows = rule_timings(measured_jobs(Records(store), Path(args.workdir)))
    if not rows:
        raise ArcbenchError(f"{store.root}: no run records to time (run the workflow first)")
    if args.json:
        print(json.dumps([r.as_dict() for r in rows], indent=1))
    else:
        print(format_timings(rows))
    return 0


def _timings_command(sub: Any) -> None:
    tim = common_options(
        sub.add_parser(
            "timings",
            help="per rule: jobs, wall and CPU seconds, peak memory (run records, benchmark files)",
        )
    )
    tim.add_argument("--workdir", default=".", help="the run's directory (its benchmarks/)")
    tim.add_argument("--json", action="store_true", help="one JSON object per rule")
    tim.set_defaults(func=cmd_timings)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ArcbenchError, OSError) as err:  # bad input: a clear message, exit 2
        print(f"arcbench: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
