"""Campaigns: seeds, determinism across workers, summaries, CLI and the pytest plugin."""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import pickle
import signal
import textwrap
import threading
import time
from pathlib import Path

import pytest
from shared_data import REFERENCE

from hri_sim.cli import cmd_campaign
from hri_sim.loop.campaign import (
    CampaignError,
    EpisodeTask,
    derive_seeds,
    format_table,
    replay_command,
    run_campaign,
    run_episode_task,
)
from hri_sim.testing import episode_count, physics_available

ROOT = Path(__file__).resolve().parents[1]
RANDOMIZED = ROOT / "scenarios" / "randomized.toml"
HAS_EPISODE = physics_available()

pytestmark = pytest.mark.skipif(not RANDOMIZED.exists(), reason="scenarios/randomized.toml missing")


def _cli(*argv: str) -> int:
    p = argparse.ArgumentParser(prog="hri-sim campaign")
    cmd_campaign.add_arguments(p)
    return cmd_campaign.run(p.parse_args(list(argv)))


def test_seeds_come_from_one_seed_sequence():
    a = derive_seeds(5, 50)
    assert a == derive_seeds(5, 50) and len(set(a)) == 50
    assert a[:10] == derive_seeds(5, 10)
    assert a != derive_seeds(6, 50)
    with pytest.raises(CampaignError):
        derive_seeds(-1, 3)


def test_same_campaign_same_summary_whatever_the_workers():
    one, r1 = run_campaign(RANDOMIZED, 120, seed=3, workers=1, abstract=True,
                           controller="naive")
    again, _ = run_campaign(RANDOMIZED, 120, seed=3, workers=1, abstract=True,
                            controller="naive")
    two, r2 = run_campaign(RANDOMIZED, 120, seed=3, workers=2, abstract=True,
                           controller="naive", chunk_size=7)
    assert one.to_dict(timing=False) == again.to_dict(timing=False) == two.to_dict(timing=False)
    assert r1 == r2
    assert two.workers == 2 and one.workers == 1


def test_summary_has_the_contract_fields_and_names_the_violations(tmp_path):
    out = tmp_path / "s.json"
    assert _cli(str(RANDOMIZED), "--abstract", "--episodes", "40", "--workers", "1",
                "--controller", "naive", "--seed", "1", "--summary", str(out)) == 0
    d = json.loads(out.read_text())
    for key in ("episodes", "episodes_per_second", "guarantee_violations",
                "assumption_violations", "episodes_with_guarantee_violation", "failing_seeds"):
        assert key in d
    assert d["episodes"] == 40 and d["episodes_per_second"] > 0
    assert d["guarantee_violations"] > 0 and d["episodes_with_guarantee_violation"] > 0
    assert d["failing_seeds"] and set(d["failing_seeds"]) <= set(derive_seeds(1, 40))
    assert any("BL'<=26" in k for k in d["by_formula"])
    f = d["first_failures"][0]
    assert f["formula"] == "BL' <= 26" and f["step"] >= 1
    assert "--episode-seed" in f["replay"] and "--controller naive" in f["replay"]


def test_the_table_shows_findings_backlog_and_throughput(capsys):
    assert _cli(str(RANDOMIZED), "--abstract", "--episodes", "30", "--workers", "1",
                "--controller", "naive") == 0
    text = capsys.readouterr().out
    assert "violated formula" in text and "Φ1" in text
    assert "backlog: min" in text and "throughput:" in text and "episodes/s" in text


def test_synthesized_campaign_is_clean():
    s, results = run_campaign(RANDOMIZED, 300, seed=11, workers=1, abstract=True)
    assert s.guarantee_violations == 0 and s.episodes_with_guarantee_violation == 0
    assert s.assumption_violations == 0 and s.failing_seeds == ()
    assert s.deliveries > 0 and 0 < s.backlog_min_percent <= s.backlog_max_percent <= 86.7
    assert len(results) == 300 and [r.index for r in results] == list(range(300))
    assert "no violations found" in format_table(s)


def test_faults_on_are_reported(tmp_path):
    out = tmp_path / "f.json"
    assert _cli(str(RANDOMIZED), "--abstract", "--episodes", "60", "--workers", "1",
                "--faults", "on", "--summary", str(out)) == 0
    d = json.loads(out.read_text())
    assert d["assumption_violations"] > 0 and d["episodes_with_assumption_violation"] > 0
    assert any(k.startswith("assumption: Φd") for k in d["by_formula"])


def test_replaying_one_episode_seed_prints_its_violations(capsys):
    seed = derive_seeds(1, 5)[0]
    assert _cli(str(RANDOMIZED), "--abstract", "--episode-seed", str(seed), "--workers", "1",
                "--controller", "naive") == 0
    text = capsys.readouterr().out
    assert f"episode seed {seed}" in text and "BL' <= 26" in text


def test_bad_input_gives_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[game]\npositions = 0\n")
    assert _cli(str(bad), "--abstract", "--episodes", "3", "--workers", "1") == 2
    err = capsys.readouterr().err
    assert "bad.toml" in err and "positions" in err
    assert _cli(str(tmp_path / "missing.toml"), "--abstract", "--episodes", "1") == 2
    assert "missing.toml" in capsys.readouterr().err
    assert _cli(str(RANDOMIZED), "--abstract", "--episodes", "-1") == 2
    with pytest.raises(CampaignError, match="controller"):
        run_campaign(RANDOMIZED, 1, abstract=True, controller="clever")


def test_a_spec_file_can_be_played_directly():
    if not REFERENCE.exists():
        pytest.skip(f"reference spec not found at {REFERENCE}")
    s, _ = run_campaign(REFERENCE, 50, workers=1, abstract=True)
    assert s.guarantee_violations == 0 and s.deliveries > 0
    naive, _ = run_campaign(REFERENCE, 20, workers=1, abstract=True, controller="naive")
    lines = REFERENCE.read_text(encoding="utf-8").splitlines()
    key = next(k for k in naive.by_formula if "G BL'<=26" in k)
    line = int(key.rsplit("line ", 1)[1].rstrip(")"))
    assert lines[line - 1].strip() == "BL' <= 26"
    with pytest.raises(CampaignError, match="physics"):
        run_campaign(REFERENCE, 1, workers=1, abstract=False)


def test_the_episode_call_is_pure_and_picklable():
    task = EpisodeTask(str(RANDOMIZED), seed=77, abstract=True, controller="naive")
    a = run_episode_task(pickle.loads(pickle.dumps(task)))
    assert a == run_episode_task(task)
    assert pickle.loads(pickle.dumps(a)) == a


def test_replay_commands():
    assert replay_command("s.toml", 5) == "hri-sim run s.toml --seed 5"
    assert replay_command("s.toml", 5, duration=120.0) == \
        "hri-sim run s.toml --seed 5 --duration 120"
    assert replay_command("s.toml", 5, "naive") == "hri-sim run s.toml --seed 5 --controller naive"
    assert "--abstract --episode-seed 5" in replay_command("s.toml", 5, abstract=True)


def test_hri_episodes_overrides_the_count(monkeypatch):
    monkeypatch.delenv("HRI_EPISODES", raising=False)
    monkeypatch.delenv("HRI_PHYSICS_EPISODES", raising=False)
    assert episode_count(7) == 7 and episode_count(2, abstract=False) == 2
    monkeypatch.setenv("HRI_EPISODES", "5000")
    assert episode_count(7) == 5000
    assert episode_count(2, abstract=False) == 50
    monkeypatch.setenv("HRI_PHYSICS_EPISODES", "6")
    assert episode_count(2, abstract=False) == 6
    monkeypatch.setenv("HRI_EPISODES", "lots")
    with pytest.raises(pytest.UsageError, match="HRI_EPISODES"):
        episode_count(7)


def test_plugin_failure_names_seed_step_formula_and_replay(pytester):
    pytester.makepyfile(test_user=textwrap.dedent(f"""
        import pytest
        from hri_sim.testing import assert_no_guarantee_violation, physics_available

        @pytest.mark.episodes(n=20, scenario={str(RANDOMIZED)!r}, abstract=True,
                              controller="naive")
        def test_batch(episodes):
            episodes.assert_no_guarantee_violations()

        @pytest.mark.episodes(n=3, scenario={str(RANDOMIZED)!r}, controller="naive")
        def test_each(episode):
            assert_no_guarantee_violation(episode)

        @pytest.mark.episodes(n=3, scenario={str(RANDOMIZED)!r})
        def test_clean(episode):
            assert_no_guarantee_violation(episode)
    """))
    result = pytester.runpytest_inprocess("-p", "hri_sim.testing", "-q", "-p", "no:cacheprovider")
    result.assert_outcomes(failed=4, passed=3)
    out = result.stdout.str()
    seed = derive_seeds(0, 3)[0]
    assert f"test_each[seed{seed}]" in out
    assert "guarantee violated in abstract episode seed" in out
    assert "BL' <= 26" in out and "BL'=" in out and "step " in out
    assert "replay: hri-sim campaign" in out and "in physics: hri-sim run" in out


def test_the_hri_sim_command_runs_a_campaign(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "cli.json"
    proc = subprocess.run([sys.executable, "-m", "hri_sim", "campaign", str(RANDOMIZED),
                           "--abstract", "--episodes", "50", "--workers", "2", "--seed", "4",
                           "--summary", str(out)], check=False, capture_output=True, text=True,
                          cwd=ROOT,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    d = json.loads(out.read_text())
    assert d["episodes"] == 50 and d["workers"] == 2 and d["guarantee_violations"] == 0
    assert "episodes/s" in proc.stdout


@pytest.mark.skipif(not HAS_EPISODE, reason="hri_sim.loop.episode (physics loop) not available yet")
def test_physics_campaign_replays_with_hri_sim_run():
    from hri_sim.loop.episode import run_episode
    from hri_sim.loop.scenario import load

    s, results = run_campaign(RANDOMIZED, 2, seed=0, workers=2, duration=60.0,
                              controller="naive")
    assert s.mode == "physics" and s.episodes == 2
    assert all(r.sim_seconds > 0 for r in results)
    ph = s.physics
    assert ph["teleports"] == sum(r.teleports for r in results)
    assert 0 < ph["joint_limit_ratio"] <= 1.0 and 0 < ph["max_actuator_force_ratio"] <= 1.0
    assert ph["first_tries"] == sum(r.dropoff_tries[0] for r in results)
    assert "teleports:" in format_table(s) and "drop-off: P(not S)" in format_table(s)
    again = run_episode(load(RANDOMIZED), seed=results[1].seed, duration=60.0,
                        controller="naive")
    assert len(again.guarantee_violations) == results[1].guarantee_violations
    assert again.deliveries == results[1].deliveries


def _pool_workers(pid: int) -> list[int]:
    """PIDs of the pool's worker processes below `pid` (read from /proc): the leaves of its
    process tree, without multiprocessing's resource tracker and fork server."""
    parent: dict[int, int] = {}
    for p in os.listdir("/proc"):
        if p.isdigit():
            try:
                with open(f"/proc/{p}/stat", encoding="ascii", errors="replace") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if fields[0] not in ("Z", "X"):
                parent[int(p)] = int(fields[1])
    below, frontier = [], {pid}
    while frontier:
        frontier = {c for c, pp in parent.items() if pp in frontier}
        below += sorted(frontier)
    out = []
    for c in below:
        try:
            cmd = Path(f"/proc/{c}/cmdline").read_bytes()
        except OSError:
            continue
        helper = b"resource_tracker" in cmd or (parent[c] == pid and b"forkserver" in cmd)
        if not helper and c not in parent.values():
            out.append(c)
    return out


@pytest.mark.skipif(not HAS_EPISODE, reason="hri_sim.loop.episode (physics loop) not available yet")
@pytest.mark.skipif(not Path("/proc").is_dir(), reason="finds the pool's workers through /proc")
def test_a_killed_local_worker_has_its_episodes_rerun_not_lost_nor_counted_twice():
    kw = {"seed": 2, "duration": 20.0, "controller": "naive"}
    killed: list[int] = []

    def kill_one() -> None:
        deadline = time.monotonic() + 60
        while not killed and time.monotonic() < deadline:
            workers = _pool_workers(os.getpid())
            if workers:
                time.sleep(0.5)  # into an episode
                os.kill(workers[-1], signal.SIGKILL)
                killed.append(workers[-1])
            time.sleep(0.02)

    killer = threading.Thread(target=kill_one)
    killer.start()
    try:
        pooled, results = run_campaign(RANDOMIZED, 4, workers=2, **kw)
    finally:
        killer.join()
    assert killed, "no pool worker was seen"
    one, r_one = run_campaign(RANDOMIZED, 4, workers=1, **kw)
    assert [r.index for r in results] == [0, 1, 2, 3] and pooled.errors == ()
    assert pooled.to_dict(timing=False) == one.to_dict(timing=False)
    assert results == r_one


def test_drop_off_tries_are_counted_from_the_trace():
    from hri_sim.loop.campaign import _merge_physics
    from hri_sim.loop.tasks import EpisodeResult, _dropoff_tries

    trace = [{"inputs": {"tries": t, "S": ok}} for t, ok in
             [(0, False), (1, False), (2, True), (0, True), (1, True), (1, False), (2, False)]]
    assert _dropoff_tries(trace) == (3, 2, 2, 1)
    base = {"mode": "physics", "controller": "synthesized", "steps": 7, "sim_seconds": 70.0,
            "end": "completed", "guarantee_violations": 0, "assumption_violations": 0}
    a = EpisodeResult(index=0, seed=1, teleports=2, joint_limit_ratio=0.5,
                      max_actuator_force_ratio=0.9, dropoff_tries=(3, 2, 2, 1), **base)
    b = EpisodeResult(index=1, seed=2, teleports=0, joint_limit_ratio=0.7,
                      max_actuator_force_ratio=0.4, dropoff_tries=(1, 0, 0, 0), items_lost=1,
                      **base)
    ph = _merge_physics([a, b])
    out = ph.pop("episodes_out_of_bounds")
    assert [(e["seed"], e["teleports"], e["items_lost"]) for e in out] == [(1, 2, 0), (2, 0, 1)]
    assert all(e["replay"].startswith("hri-sim run ") for e in out)
    assert ph == {"teleports": 2, "teleports_max": 2, "joint_limit_ratio": 0.7,
                  "max_actuator_force_ratio": 0.9, "first_tries": 4, "first_failed": 2,
                  "retries": 2, "retries_failed": 1, "p_not_s_first": 0.5, "p_not_s_retry": 0.5,
                  "at_most_two_tries_held": 0.5, "items_lost": 1}


def test_out_of_bounds_lines_name_the_first_contact_only_when_there_was_one():
    s, _ = run_campaign(RANDOMIZED, 2, seed=11, workers=1, abstract=True)
    episode = {"seed": 7, "joint_limit_ratio": 0.98, "joint_limit_joint": "base (planar)",
               "robot_person_contacts": 0, "first_contact": None, "teleports": 0,
               "items_lost": 1, "replay": "hri-sim run X --seed 7 --duration 600"}
    touched = {**episode, "seed": 8, "robot_person_contacts": 3,
               "first_contact": {"time": 12.5,
                                 "pairs": [["hsrb/torso_collision", "worker/palm_right"]]}}
    physics = {"teleports": 0, "teleports_max": 0, "joint_limit_ratio": 0.98,
               "max_actuator_force_ratio": 1.0, "items_lost": 1, "first_tries": 0,
               "first_failed": 0, "retries": 0, "retries_failed": 0, "p_not_s_first": None,
               "p_not_s_retry": None, "at_most_two_tries_held": None,
               "episodes_out_of_bounds": [episode, touched]}
    lines = [x for x in format_table(dataclasses.replace(s, physics=physics)).splitlines()
             if "OUT OF BOUNDS" in x]
    assert "seed 7" in lines[0] and "0 contact ticks, 0 teleports, 1 items lost" in lines[0]
    assert "None" not in lines[0]
    assert "3 contact ticks (first at 12.5 s: [['hsrb/torso_collision', 'worker/palm_right']])" \
        in lines[1]
