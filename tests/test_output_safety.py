"""Issue 8: the output directory never loses a user's file; the design input is read once.

The CLI runs in-process (``strainwave.cli.main``) except where a real signal or a real stdin /
FIFO is needed (``subprocess``).  ``--example seed-L80 --no-bundle`` keeps most runs under a
second; one test writes the full bundle.
"""

from __future__ import annotations

import ast
import codecs
import hashlib
import importlib
import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from strainwave.cli import main
from strainwave.io import outdir
from strainwave.io.config import preset_text
from strainwave.io.manifest import MANIFEST_NAME, verify_manifest
from strainwave.io.outdir import BACKUP_TAG, TMP_TAG, Interrupted, critical, handle_signals

SEED = ["--example", "seed-L80"]
SEED_TEXT = preset_text("seed-L80")
FAST = [*SEED, "--no-bundle"]
NO_BUNDLE_FILES = {"input.toml", "results.json", MANIFEST_NAME}


# --- helpers ----------------------------------------------------------------------------------


def hashes(root: Path) -> dict[str, str]:
    """SHA-256 of every file under ``root`` (hidden ones included), by relative path."""
    return {
        p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(root.rglob("*"))
        if p.is_file()
    }


def leftovers(*dirs: Path) -> list[str]:
    """Temporary or backup directories of a run found in ``dirs`` (should be none)."""
    found = []
    for d in dirs:
        if d.is_dir():
            found += [p.name for p in d.iterdir() if TMP_TAG in p.name or BACKUP_TAG in p.name]
    return found


def one_error_line(err: str, start: str = "strainwave: error: --out: ") -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(start), err
    assert "Traceback" not in err
    return lines[0]


@pytest.fixture
def no_design(monkeypatch):
    """Make any call of design() fail the test: the check must come before the computation."""
    mod = importlib.import_module("strainwave.design")

    def boom(*a, **k):
        raise AssertionError("design() was called")

    monkeypatch.setattr(mod, "design", boom)


def run_ok(out: Path, *extra: str) -> None:
    assert main(["design", *FAST, "--out", str(out), *extra]) == 0


def fake_old_bundle(out: Path, files: dict[str, bytes]) -> None:
    """An old strainwave bundle in ``out`` whose manifest lists ``files``."""
    out.mkdir(parents=True, exist_ok=True)
    entries = []
    for rel, data in files.items():
        (out / rel).parent.mkdir(parents=True, exist_ok=True)
        (out / rel).write_bytes(data)
        entries.append({"path": rel, "size": len(data), "sha256": hashlib.sha256(data).hexdigest()})
    manifest = {"format": "strainwave-manifest", "format_version": 1, "files": entries}
    (out / MANIFEST_NAME).write_text(json.dumps(manifest))


def listed(out: Path) -> set[str]:
    return {f["path"] for f in json.loads((out / MANIFEST_NAME).read_text())["files"]}


# --- a new directory, the manifest of every run ------------------------------------------------


def test_new_dir_gets_a_manifest_listing_exactly_its_files(tmp_path, capsys):
    out = tmp_path / "res"
    run_ok(out)
    assert {p.name for p in out.iterdir()} == NO_BUNDLE_FILES
    assert listed(out) == {"input.toml", "results.json"}
    assert verify_manifest(out) == []
    assert (out / "input.toml").read_bytes() == SEED_TEXT.encode("utf-8")
    man = json.loads((out / MANIFEST_NAME).read_text())
    assert man["input"]["text"] == SEED_TEXT
    assert man["input"]["sha256"] == hashlib.sha256(SEED_TEXT.encode()).hexdigest()
    assert leftovers(tmp_path) == []
    assert "wrote" in capsys.readouterr().out


# --- unusable --out: exit 2 naming --out, before the computation --------------------------------


def test_out_is_an_existing_file(tmp_path, capsys, no_design):
    f = tmp_path / "results.txt"
    f.write_text("mine")
    assert main(["design", *FAST, "--out", str(f)]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "exists and is not a directory" in line
    assert f.read_text() == "mine" and leftovers(tmp_path) == []


def test_out_with_missing_parent(tmp_path, capsys, no_design):
    out = tmp_path / "nope" / "res"
    assert main(["design", *FAST, "--out", str(out)]) == 2
    assert "does not exist" in one_error_line(capsys.readouterr().err)
    assert not (tmp_path / "nope").exists()


def test_out_in_a_location_that_cannot_be_written(tmp_path, capsys, no_design):
    # /proc refuses new directories even to root
    assert main(["design", *FAST, "--out", "/proc/strainwave-test-out"]) == 2
    one_error_line(capsys.readouterr().err)
    assert not os.path.exists("/proc/strainwave-test-out")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_out_in_a_read_only_directory(tmp_path, capsys, no_design):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert main(["design", *FAST, "--out", str(ro / "res")]) == 2
        assert "not writable" in one_error_line(capsys.readouterr().err)
        assert list(ro.iterdir()) == []
    finally:
        ro.chmod(0o755)


def test_non_empty_dir_without_manifest_refused_before_computation(tmp_path, capsys, no_design):
    out = tmp_path / "res"
    out.mkdir()
    (out / "notes.txt").write_text("my notes")
    t0 = time.perf_counter()
    assert main(["design", *FAST, "--out", str(out)]) == 2
    assert time.perf_counter() - t0 < 2.0
    line = one_error_line(capsys.readouterr().err)
    assert "not empty" in line and "--force" in line
    assert hashes(out) == {"notes.txt": hashlib.sha256(b"my notes").hexdigest()}
    assert leftovers(tmp_path) == []


def test_foreign_manifest_is_not_a_bundle(tmp_path, capsys, no_design):
    out = tmp_path / "res"
    out.mkdir()
    (out / MANIFEST_NAME).write_text('{"format": "something-else", "files": []}')
    assert main(["design", *FAST, "--out", str(out)]) == 2
    assert "not a strainwave manifest" in one_error_line(capsys.readouterr().err)


# --- an earlier bundle / --force: only our files ------------------------------------------------


def test_force_writes_only_strainwave_files(tmp_path):
    out = tmp_path / "res"
    (out / "plots").mkdir(parents=True)
    (out / "notes.txt").write_text("my notes")
    (out / "plots" / "mine.png").write_bytes(b"\x89PNG user figure")
    before = hashes(out)
    run_ok(out, "--force")
    after = hashes(out)
    assert {k: after[k] for k in before} == before  # every user file byte-identical
    assert set(after) == set(before) | NO_BUNDLE_FILES
    assert sorted(verify_manifest(out)) == [
        "notes.txt: present but not in the manifest",
        "plots/mine.png: present but not in the manifest",
    ]
    assert leftovers(tmp_path, out) == []


def test_out_dot_never_touches_user_content(tmp_path, monkeypatch):
    work = tmp_path / "proj"
    (work / "plots").mkdir(parents=True)
    (work / "plots" / "sketch.svg").write_text("<svg/>")
    (work / "design.toml").write_text(SEED_TEXT)
    monkeypatch.chdir(work)
    assert main(["design", *FAST, "--out", "."]) == 2  # not empty, no manifest
    assert main(["design", "design.toml", "--no-bundle", "--out", ".", "--force"]) == 0
    assert (work / "plots" / "sketch.svg").read_text() == "<svg/>"
    assert main(["design", "design.toml", "--no-bundle", "--out", "."]) == 0  # now a bundle
    assert (work / "plots" / "sketch.svg").read_text() == "<svg/>"
    assert (work / "design.toml").read_text() == SEED_TEXT
    assert leftovers(tmp_path, work) == []


def test_full_bundle_keeps_user_files_and_drops_its_own_stale_files(tmp_path):
    out = tmp_path / "res"
    assert main(["design", *SEED, "--out", str(out)]) == 0
    assert verify_manifest(out) == []
    bundle_files = listed(out)
    assert any(f.startswith("plots/") for f in bundle_files)
    assert any(f.startswith("tables/") for f in bundle_files)
    (out / "plots" / "mine.txt").write_text("user file inside plots/")
    (out / "notes.txt").write_text("user file")
    user = {
        "notes.txt": "notes.txt: present but not in the manifest",
        "plots/mine.txt": "plots/mine.txt: present but not in the manifest",
    }
    # the same bundle again: every listed file replaced, the user's kept
    assert main(["design", *SEED, "--out", str(out)]) == 0
    assert listed(out) == bundle_files
    assert sorted(verify_manifest(out)) == sorted(user.values())
    assert (out / "plots" / "mine.txt").read_text() == "user file inside plots/"
    # a smaller bundle: the files of the old one it does not produce are removed
    run_ok(out)
    assert listed(out) == {"input.toml", "results.json"}
    assert sorted(verify_manifest(out)) == sorted(user.values())
    present = {p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()}
    assert present == NO_BUNDLE_FILES | set(user)
    assert not (out / "tables").exists() and not (out / "profiles").exists()  # emptied: gone
    assert (out / "plots" / "mine.txt").read_text() == "user file inside plots/"
    assert leftovers(tmp_path, out) == []


def test_stale_solids_of_an_old_cad_run_are_removed(tmp_path):
    out = tmp_path / "res"
    fake_old_bundle(
        out,
        {
            "results.json": b"{}",
            "circular_spline.step": b"ISO-10303-21; old solid",
            "circular_spline.stl": b"solid old",
            "cad_checks.json": b"{}",
        },
    )
    (out / "flexspline.step").write_bytes(b"not listed: the user's")
    run_ok(out)
    assert not (out / "circular_spline.step").exists()
    assert not (out / "circular_spline.stl").exists()
    assert not (out / "cad_checks.json").exists()
    assert (out / "flexspline.step").read_bytes() == b"not listed: the user's"
    assert listed(out) == {"input.toml", "results.json"}
    assert verify_manifest(out) == ["flexspline.step: present but not in the manifest"]


def test_unlisted_file_where_a_new_one_goes_is_not_overwritten(tmp_path, capsys):
    out = tmp_path / "res"
    fake_old_bundle(out, {"input.toml": b"old input"})
    (out / "results.json").write_text("the user's own results.json")
    before = hashes(out)
    assert main(["design", *FAST, "--out", str(out)]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "results.json" in line and "--force" in line
    assert hashes(out) == before and leftovers(tmp_path, out) == []
    run_ok(out, "--force")  # asked for: replaced
    assert verify_manifest(out) == []


def test_hostile_manifest_paths_are_never_touched(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("outside")
    out = tmp_path / "res"
    out.mkdir()
    entries = [{"path": p, "size": 1, "sha256": "0"} for p in ("../victim.txt", str(victim))]
    (out / MANIFEST_NAME).write_text(
        json.dumps({"format": "strainwave-manifest", "files": entries})
    )
    run_ok(out)
    assert victim.read_text() == "outside"
    assert verify_manifest(out) == []


def _fake_solids(monkeypatch, names):
    """Replace the CAD build by one that writes ``names`` (no OCC needed)."""
    entry = importlib.import_module("strainwave.cad.entry")

    def fake(params, result, out_dir, **kw):
        paths = []
        for n in names:
            (Path(out_dir) / n).write_bytes(f"solid {n}".encode())
            paths.append(Path(out_dir) / n)
        return paths

    monkeypatch.setattr(entry, "run_cad_checked", fake)


def test_cad_runs_record_their_solids_and_drop_stale_ones(tmp_path, monkeypatch):
    out = tmp_path / "res"
    _fake_solids(monkeypatch, ["circular_spline.step", "flexspline.step"])
    assert main(["design", *FAST, "--cad", "--out", str(out)]) == 0
    assert listed(out) == {"input.toml", "results.json", "circular_spline.step", "flexspline.step"}
    assert verify_manifest(out) == []
    # `strainwave cad` building fewer parts: the solid it no longer builds goes
    _fake_solids(monkeypatch, ["circular_spline.step"])
    assert main(["cad", *SEED, "--out", str(out)]) == 0
    assert listed(out) == {"input.toml", "results.json", "circular_spline.step"}
    assert not (out / "flexspline.step").exists()
    assert verify_manifest(out) == []


# --- the switch: all or nothing ------------------------------------------------------------------


def _old_bundle_with_user_file(out: Path) -> dict[str, str]:
    run_ok(out)
    (out / "notes.txt").write_text("user file")
    # make the old bundle differ from the new one, so that a mix would show
    man = json.loads((out / MANIFEST_NAME).read_text())
    (out / "input.toml").write_text("# old input\n")
    for f in man["files"]:
        if f["path"] == "input.toml":
            f["sha256"] = hashlib.sha256(b"# old input\n").hexdigest()
            f["size"] = len(b"# old input\n")
    (out / MANIFEST_NAME).write_text(json.dumps(man))
    return hashes(out)


@pytest.mark.parametrize("fail_at", [1, 2, 3, 4, 5, 6])
def test_failure_during_the_switch_leaves_the_old_bundle(tmp_path, capsys, monkeypatch, fail_at):
    out = tmp_path / "res"
    before = _old_bundle_with_user_file(out)
    real = os.replace
    calls = []

    def flaky(src, dst):
        if BACKUP_TAG not in str(dst) and not str(dst).startswith(str(out)):
            return real(src, dst)  # not a move of the switch
        calls.append(dst)
        if len(calls) == fail_at:
            raise OSError(28, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(os, "replace", flaky)
    assert main(["design", *FAST, "--out", str(out)]) == 4
    monkeypatch.setattr(os, "replace", real)
    line = one_error_line(capsys.readouterr().err)
    assert "No space left" in line and "put back" in line
    # 3 old files moved aside, then the 3 new ones in; what had moved aside was moved back
    assert len(calls) == fail_at + min(fail_at - 1, 3)
    assert hashes(out) == before
    assert leftovers(tmp_path, out) == []


def test_failed_rename_of_a_new_dir_leaves_nothing(tmp_path, capsys, monkeypatch):
    def fail(src, dst):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(os, "rename", fail)
    assert main(["design", *FAST, "--out", str(tmp_path / "res")]) == 4
    one_error_line(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


def test_signal_in_the_middle_of_the_switch_is_held_back(tmp_path, capsys, monkeypatch):
    out = tmp_path / "res"
    _old_bundle_with_user_file(out)
    real = os.replace
    calls = []

    def replace_then_sigterm(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            os.kill(os.getpid(), signal.SIGTERM)
        return real(src, dst)

    monkeypatch.setattr(os, "replace", replace_then_sigterm)
    assert main(["design", *FAST, "--out", str(out)]) == 128 + signal.SIGTERM
    assert capsys.readouterr().err.strip() == "strainwave: interrupted (SIGTERM)"
    assert len(calls) == 6  # the switch finished: the complete new bundle
    assert (out / "input.toml").read_bytes() == SEED_TEXT.encode()
    assert verify_manifest(out) == ["notes.txt: present but not in the manifest"]
    assert leftovers(tmp_path, out) == []


def test_critical_defers_a_signal_to_its_end():
    seen = []
    old = signal.getsignal(signal.SIGHUP)
    with handle_signals():
        with pytest.raises(Interrupted) as info:
            with critical():
                os.kill(os.getpid(), signal.SIGHUP)
                time.sleep(0.05)
                seen.append("block finished")
        assert info.value.signum == signal.SIGHUP
    assert seen == ["block finished"]
    assert signal.getsignal(signal.SIGHUP) == old  # restored


# --- real signals to a real process ----------------------------------------------------------

_SLOW = textwrap.dedent(
    """
    import importlib, os, sys, time
    phase, marker, pause = sys.argv[1], sys.argv[2], float(sys.argv[3])

    def mark():
        open(marker, "w").close()
        time.sleep(pause)

    if phase == "design":
        mod = importlib.import_module("strainwave.design")
        real_design = mod.design

        def slow_design(*a, **k):
            r = real_design(*a, **k)
            mark()
            return r

        mod.design = slow_design
    else:  # the new files are in the temporary directory, the manifest just written
        import strainwave.io.manifest as m
        real_write = m.write_manifest

        def slow_write(*a, **k):
            p = real_write(*a, **k)
            mark()
            return p

        m.write_manifest = slow_write
    from strainwave.cli import main
    sys.exit(main(sys.argv[4:]))
    """
)


def _signal_mid_run(tmp_path, out, sig, phase, pause=60.0, **popen):
    """Run a design that pauses at ``phase``; send ``sig`` there; return (status, stderr)."""
    marker = tmp_path / "marker"
    cmd = [sys.executable, "-c", _SLOW, phase, str(marker), str(pause)]
    proc = subprocess.Popen(
        [*cmd, "design", *FAST, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **popen,
    )
    try:
        deadline = time.monotonic() + 60
        while not marker.exists():
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "the run never reached the marker"
            time.sleep(0.02)
        assert leftovers(tmp_path) != []  # the new files were being written, in a temp dir
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err


@pytest.mark.parametrize(
    "sig,phase",
    [
        (signal.SIGTERM, "design"),
        (signal.SIGHUP, "design"),
        (signal.SIGINT, "design"),
        (signal.SIGTERM, "write"),
        (signal.SIGHUP, "write"),
    ],
    ids=lambda v: getattr(v, "name", v),
)
def test_signal_mid_run_leaves_the_old_bundle_byte_identical(tmp_path, sig, phase):
    out = tmp_path / "res"
    before = _old_bundle_with_user_file(out)
    status, err = _signal_mid_run(tmp_path, out, sig, phase)
    assert status == 128 + sig
    assert err.strip() == f"strainwave: interrupted ({sig.name})"
    assert hashes(out) == before
    assert leftovers(tmp_path, out) == []


def test_an_ignored_sighup_stays_ignored(tmp_path):
    """Under ``nohup`` (SIGHUP ignored) a hang-up must not stop the run."""
    out = tmp_path / "res"
    _old_bundle_with_user_file(out)

    def ignore_hup():
        signal.signal(signal.SIGHUP, signal.SIG_IGN)

    status, err = _signal_mid_run(
        tmp_path, out, signal.SIGHUP, "design", pause=1.0, preexec_fn=ignore_hup
    )
    assert status == 0, err
    assert (out / "input.toml").read_bytes() == SEED_TEXT.encode()  # the new bundle
    assert verify_manifest(out) == ["notes.txt: present but not in the manifest"]
    assert leftovers(tmp_path, out) == []


# --- the design input: read once, exact bytes, strict UTF-8 ----------------------------------


def _cli(args, *, cwd=None, stdin=None, timeout=60):
    return subprocess.run(
        [sys.executable, "-m", "strainwave", *args],
        cwd=cwd,
        input=stdin,
        capture_output=True,
        timeout=timeout,
    )


@pytest.mark.parametrize("config", ["-", "/dev/stdin"])
def test_stdin_designs_and_input_toml_holds_the_bytes_sent(tmp_path, config):
    data = codecs.BOM_UTF8 + SEED_TEXT.encode("utf-8")  # a BOM is tolerated and kept
    out = tmp_path / "res"
    proc = _cli(["design", config, "--no-bundle", "--out", str(out)], stdin=data)
    assert proc.returncode == 0, proc.stderr
    assert (out / "input.toml").read_bytes() == data
    man = json.loads((out / MANIFEST_NAME).read_text(encoding="utf-8"))
    assert man["input"]["sha256"] == hashlib.sha256(data).hexdigest()
    assert man["input"]["text"].encode("utf-8") == data
    assert verify_manifest(out) == []


def test_fifo_is_read_once(tmp_path):
    fifo = tmp_path / "design.toml"
    os.mkfifo(fifo)
    data = SEED_TEXT.encode("utf-8")

    def writer():
        with open(fifo, "wb") as fh:  # blocks until the CLI opens it; one writer, once
            fh.write(data)

    t = threading.Thread(target=writer, daemon=True)
    t.start()
    out = tmp_path / "res"
    # a second open of the FIFO would block for ever: the timeout turns that into a failure
    proc = _cli(["design", str(fifo), "--no-bundle", "--out", str(out)], timeout=60)
    t.join(5)
    assert proc.returncode == 0, proc.stderr
    assert (out / "input.toml").read_bytes() == data


def test_relative_measured_file_resolves_against_the_config_dir(tmp_path):
    presets = Path(importlib.import_module("strainwave").__file__).parent / "presets"
    cfg_dir, elsewhere = tmp_path / "cfg", tmp_path / "elsewhere"
    cfg_dir.mkdir()
    elsewhere.mkdir()
    text = preset_text("seed-L80-measured")
    csv = "seed-L80-measured.csv"
    assert f'measured_file = "{csv}"' in text
    shutil.copy(presets / csv, cfg_dir / csv)
    (cfg_dir / "d.toml").write_text(text)
    out = tmp_path / "res"
    ok = _cli(["design", str(cfg_dir / "d.toml"), "--no-bundle", "--out", str(out)], cwd=elsewhere)
    assert ok.returncode == 0, ok.stderr
    # from stdin, relative names resolve against the current directory
    out2 = tmp_path / "res2"
    args = ["design", "-", "--no-bundle", "--out", str(out2)]
    assert _cli(args, cwd=cfg_dir, stdin=text.encode()).returncode == 0
    assert (out2 / "input.toml").read_bytes() == text.encode()
    out3 = tmp_path / "res3"
    bad = _cli(
        ["design", "-", "--no-bundle", "--out", str(out3)], cwd=elsewhere, stdin=text.encode()
    )
    assert bad.returncode == 2, bad.stderr
    assert csv.encode() in bad.stderr and b"Traceback" not in bad.stderr
    assert not out3.exists()


@pytest.mark.parametrize(
    "content,what",
    [
        (SEED_TEXT.encode("utf-16"), "looks like UTF-16"),
        (SEED_TEXT.encode("utf-16-le"), "looks like UTF-16"),
        (bytes(range(256)) * 4, "not UTF-8 text"),
        (b"# caf\xe9\n" + SEED_TEXT.encode(), "not UTF-8 text"),
    ],
    ids=["utf16-bom", "utf16-le", "binary", "latin1"],
)
def test_non_utf8_design_file_is_an_input_error(tmp_path, capsys, no_design, content, what):
    cfg = tmp_path / "bad.toml"
    cfg.write_bytes(content)
    out = tmp_path / "res"
    assert main(["design", str(cfg), "--no-bundle", "--out", str(out)]) == 2
    line = one_error_line(capsys.readouterr().err, "strainwave: error: ")
    assert str(cfg) in line and what in line
    assert not out.exists() and leftovers(tmp_path) == []


def test_directory_as_config(tmp_path, capsys, no_design):
    assert main(["design", str(tmp_path), "--no-bundle", "--out", str(tmp_path / "r")]) == 2
    line = one_error_line(capsys.readouterr().err, "strainwave: error: ")
    assert "is a directory" in line and str(tmp_path) in line
    assert not (tmp_path / "r").exists()


def test_config_and_example_together(tmp_path, capsys, no_design):
    cfg = tmp_path / "d.toml"
    cfg.write_text(SEED_TEXT)
    out = tmp_path / "res"
    assert main(["design", str(cfg), *FAST, "--out", str(out)]) == 2
    line = one_error_line(capsys.readouterr().err, "strainwave: error: ")
    assert "--example" in line and "not both" in line
    assert not out.exists() and leftovers(tmp_path) == []
    assert main(["design", "--no-bundle", "--out", str(out)]) == 2  # neither
    assert "CONFIG" in one_error_line(capsys.readouterr().err, "strainwave: error: ")
    assert not out.exists() and leftovers(tmp_path) == []


def test_outdir_module_has_no_cli_words():
    tree = ast.parse(Path(outdir.__file__).read_text())
    imported = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    imported |= {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert "argparse" not in imported
    docstrings = {
        id(n.body[0].value)
        for n in ast.walk(tree)
        if isinstance(n, ast.Module | ast.ClassDef | ast.FunctionDef)
        and n.body
        and isinstance(n.body[0], ast.Expr)
    }
    messages = [
        n.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docstrings
    ]
    assert messages and not [m for m in messages if "--out" in m or "--force" in m]
