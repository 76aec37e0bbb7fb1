"""strainwave ui in a real browser: Playwright (Python) driving Debian's chromium (its
executable, nothing downloaded), against the app on 127.0.0.1.  Every request the pages make is
recorded; screenshots go to the test's tmp dir (printed, kept by pytest's tmp_path retention).

The page is polled with ``page.evaluate`` (the app's Content-Security-Policy forbids the string
eval that ``wait_for_function`` uses).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time

import pytest

pytest.importorskip("starlette")
sync_api = pytest.importorskip("playwright.sync_api")

from strainwave.io.config import preset_dir  # noqa: E402
from strainwave.ui.app import create_app  # noqa: E402
from strainwave.ui.server import running  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = [
    pytest.mark.browser,
    pytest.mark.slow,
    pytest.mark.skipif(CHROMIUM is None, reason="Debian chromium is not installed (setup.sh)"),
]
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
W0 = "wave_generator.deformation_coefficient"


def _has_cad() -> bool:
    try:
        import build123d  # noqa: F401
    except ImportError:
        return False
    return True


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    d = tmp_path_factory.mktemp("ui-screenshots")
    print(f"\nscreenshots: {d}")
    return d


@pytest.fixture(scope="module")
def site():
    """The app (CAD worker warmed up at start) on a free loopback port, and a browser."""
    app = create_app(prewarm_cad=_has_cad())
    requests: list[str] = []
    with running(app) as url, sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, timeout=60_000)
        try:
            yield {"url": url, "app": app, "browser": browser, "requests": requests}
        finally:
            browser.close()


def _context(site):
    ctx = site["browser"].new_context(
        viewport={"width": 1400, "height": 1000}, accept_downloads=True
    )
    base = site["url"]

    def route(r):
        site["requests"].append(r.request.url)
        if r.request.url.startswith(base + "/") or r.request.url.startswith(("data:", "blob:")):
            r.continue_()
        else:
            r.abort()  # recorded above: the offline test fails on it

    ctx.route("**/*", route)
    ctx.on("request", lambda req: site["requests"].append(req.url))
    return ctx


def wait_for(page, js: str, timeout: float = 30.0):
    t = time.monotonic()
    while time.monotonic() - t < timeout:
        v = page.evaluate(js)
        if v:
            return v
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {js}; state {page.evaluate('strainwave.status')}")


def open_page(ctx, url: str):
    page = ctx.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    wait_for(page, "window.strainwave && strainwave.designs >= 1 && strainwave.status === 'ok'", 60)
    page.errors = errors  # type: ignore[attr-defined]
    return page


def table(page) -> list[dict[str, str]]:
    return page.evaluate(
        "() => { const r = strainwave.result; "
        "return r.rows.map(row => Object.fromEntries(r.columns.map((c, i) => [c, row[i]]))); }"
    )


def shown_theta2(page, section: int = 1) -> str:
    return page.inner_text(
        f'#sections tr[data-section="{section}"] td[data-col="theta2_right_deg"]'
    )


def map_z(page) -> list:
    return page.evaluate("() => document.getElementById('map').data[0].z")


def set_field(page, key: str, text: str) -> None:
    page.locator(f'.field[data-key="{key}"] input').fill(text)


@pytest.fixture(scope="module")
def seed_page(site, shots):
    ctx = _context(site)
    page = open_page(ctx, site["url"] + "/")
    page.screenshot(path=str(shots / "01-open-seed-L80.png"))
    yield page
    ctx.close()


def test_open_shows_seed_l80_table_theta2_section_1(seed_page):
    assert seed_page.evaluate("strainwave.result.name") == "seed-L80"
    assert round(float(shown_theta2(seed_page, 1)), 4) == 1.0786
    assert seed_page.locator("#sections tbody tr").count() == 9
    assert seed_page.locator("#checks li").count() >= 10
    # the form: units, ranges and help from the spec, only fields of the selection shown
    row = seed_page.locator('.field[data-key="gear.module_mm"]')
    assert row.locator(".unit").inner_text() == "mm"
    assert row.locator(".range").inner_text() == "[0.05, 10] mm"
    assert seed_page.locator('.field[data-key="gear.dcta.pressure_angle_deg"]').is_hidden()
    assert seed_page.errors == []  # type: ignore[attr-defined]


def test_change_w0_updates_table_and_map_within_a_second(seed_page, shots):
    """Issue 13: <= 1 s from the edit to the updated table and plots (median of 3 edits)."""
    latencies = []
    for value in ("1.12", "1.08", "1.1"):
        before_t2, before_z = shown_theta2(seed_page), map_z(seed_page)
        n = seed_page.evaluate("strainwave.designs")
        set_field(seed_page, W0, value)
        wait_for(seed_page, f"strainwave.designs > {n} && strainwave.status === 'ok'")
        after_t2, after_z = shown_theta2(seed_page), map_z(seed_page)
        assert after_t2 != before_t2 and after_z != before_z
        timing = seed_page.evaluate("strainwave.timing")
        latency = seed_page.evaluate("strainwave.lastLatencyMs")
        latencies.append(latency)
        print(f"\nedit w0* = {value} -> table and plots: {latency:.0f} ms ({json.dumps(timing)})")
        assert not timing["memo"]
        # the app's own share (debounce, request, JSON, drawing) of every edit
        assert latency - timing["design_ms"] <= 600  # 0.26-0.52 s seen at load 5-7
    median = sorted(latencies)[1]
    load = os.getloadavg()[0]
    print(f"median edit -> table and plots: {median:.0f} ms (load {load:.1f})")
    # the whole edit within 1 s when the machine has a core to give (on this 2-core machine
    # shared with other work the quick design alone took 0.65-0.95 s at load 5-7)
    if load <= (os.cpu_count() or 1) and not os.environ.get("CI"):
        assert median <= 1000
    # the checks the quick design leaves out come right after (SW-KIN-001)
    wait_for(seed_page, "strainwave.checksFor === strainwave.seq")
    codes = seed_page.evaluate("strainwave.result.checks.map(c => c.code)")
    assert "SW-KIN-001" in codes
    assert seed_page.locator('#checks li[data-code="SW-KIN-001"]').count() == 1
    seed_page.screenshot(path=str(shots / "02-w0-1.1.png"))
    # hover: plotly's hover label names phi, the section and j
    box = seed_page.locator("#map .nsewdrag").first.bounding_box()
    seed_page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    label = wait_for(
        seed_page,
        "() => { const t = document.querySelector('#map .hovertext'); return t && t.textContent; }",
        10,
    )
    assert "φ =" in label and "section" in label and "j =" in label


def test_invalid_module_shows_the_cli_message_inline_and_computes_nothing(
    site, seed_page, tmp_path
):
    designer = site["app"].state.designer
    computed, shown = designer.computed, shown_theta2(seed_page)
    z = map_z(seed_page)
    set_field(seed_page, "gear.module_mm", "0.01")
    wait_for(seed_page, "strainwave.status === 'invalid'")
    msg = seed_page.inner_text('.field[data-key="gear.module_mm"] .error')
    # the CLI on the same design file
    toml = preset_dir() / "seed-L80.toml"
    bad = tmp_path / "bad.toml"
    bad.write_text(toml.read_text().replace("module_mm = 0.5\n", "module_mm = 0.01\n"))
    out = subprocess.run(
        [sys.executable, "-m", "strainwave", "design", str(bad), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2
    assert out.stderr.strip() == f"strainwave: error: {msg}"
    assert designer.computed == computed
    assert shown_theta2(seed_page) == shown and map_z(seed_page) == z
    assert seed_page.locator("#stale").is_visible()
    set_field(seed_page, "gear.module_mm", "0.5")
    wait_for(seed_page, "strainwave.status === 'ok'")


def test_downloaded_design_file_reproduces_the_page_with_strainwave_design(seed_page, tmp_path):
    n = seed_page.evaluate("strainwave.designs")
    set_field(seed_page, W0, "1.05")
    assert seed_page.evaluate("strainwave.status") == "editing"
    wait_for(seed_page, f"strainwave.designs > {n} && strainwave.status === 'ok'")
    page_rows = table(seed_page)
    with seed_page.expect_download() as dl:
        seed_page.click("#dl-design")
    path = tmp_path / dl.value.suggested_filename
    dl.value.save_as(path)
    out = tmp_path / "out"
    run = subprocess.run(
        [sys.executable, "-m", "strainwave", "design", str(path), "--out", str(out), "--no-bundle"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    from strainwave.io.tables import fmt

    # the CLI's numbers (results.json of the downloaded file) against the page's table cells
    cli = json.loads((out / "results.json").read_text())
    assert cli["input"]["wave_generator"]["deformation_coefficient"] == 1.05
    pairs = {
        "theta2_right_deg": ("theta2_deg", 6),
        "theta2_left_deg": ("theta2_left_deg", 6),
        "w0_mm": ("w0_mm", 6),
        "space_width_mm": ("space_width_mm", 6),
        "x2": ("x2", 6),
        "axial_position_mm": ("axial_position_mm", 4),
    }
    assert len(cli["sections"]) == len(page_rows) == 9
    for sec, row in zip(cli["sections"], page_rows, strict=True):
        for col, (key, dec) in pairs.items():
            assert fmt(sec[key], dec) == row[col], (sec["index"], col)
    assert page_rows[0]["w0_mm"] != "0.527426"  # the changed design, not the preset


def test_reload_reproduces_the_design_from_the_url(seed_page):
    rows = table(seed_page)
    url = seed_page.url
    assert "?s=" in url
    seed_page.reload()
    wait_for(
        seed_page, "window.strainwave && strainwave.status === 'ok' && strainwave.designs >= 1"
    )
    assert table(seed_page) == rows


def test_two_sessions_do_not_share_state(site, seed_page):
    ctx = _context(site)
    try:
        other = open_page(ctx, site["url"] + "/")
        assert round(float(shown_theta2(other)), 4) == 1.0786  # the server's design, untouched
        mine = shown_theta2(seed_page)
        assert mine != shown_theta2(other)  # seed_page has w0* = 1.05
        set_field(other, W0, "0.9")
        wait_for(other, "strainwave.status === 'ok' && strainwave.designs >= 2")
        time.sleep(0.3)
        assert float(seed_page.evaluate(f"strainwave.values['{W0}']")) == 1.05
        assert shown_theta2(seed_page) == mine != shown_theta2(other)
        assert other.evaluate("strainwave.job") is None
    finally:
        ctx.close()


def test_preset_selection_and_measured_csv_upload(site, shots):
    ctx = _context(site)
    try:
        page = open_page(ctx, site["url"] + "/")
        page.select_option("#preset", "seed-L50")
        wait_for(page, "strainwave.status === 'ok' && strainwave.result.name === 'seed-L50'")
        assert "?s=" in page.url and page.locator("#sections tbody tr").count() > 0
        # the measured data of seed-L80 covers its own cup: back to seed-L80, then upload
        page.select_option("#preset", "seed-L80")
        wait_for(page, "strainwave.status === 'ok' && strainwave.result.name === 'seed-L80'")
        page.select_option('.field[data-key="wave_generator.shape"] select', "measured")
        wait_for(page, "strainwave.status === 'invalid'")
        err = page.inner_text('.field[data-key="wave_generator.measured_data"] .error')
        assert err.startswith("wave_generator.measured_file: is required")
        page.set_input_files(
            '.field[data-key="wave_generator.measured_data"] input[type=file]',
            str(preset_dir() / "seed-L80-measured.csv"),
        )
        wait_for(page, "strainwave.status === 'ok'", 60)
        assert page.locator('.field[data-key="wave_generator.measured_data"]').is_visible()
        assert "stations" in page.inner_text('.field[data-key="wave_generator.measured_data"]')
        page.screenshot(path=str(shots / "03-measured-upload.png"))
    finally:
        ctx.close()


@pytest.mark.cad
@pytest.mark.skipif(not _has_cad(), reason="needs the cad extra (build123d)")
def test_3d_view_shows_a_non_empty_scene_and_a_cancelled_full_ring(site, seed_page, shots):
    from PIL import Image

    t = time.monotonic()
    seed_page.click("#cad-few")
    wait_for(seed_page, "strainwave.scene.meshes >= 1 && strainwave.scene.triangles > 100", 120)
    elapsed = time.monotonic() - t
    print(f"\n3D view of 5 teeth: {elapsed:.2f} s, {seed_page.evaluate('strainwave.scene')}")
    assert seed_page.evaluate("strainwave.job.state") == "done"
    png = shots / "04-3d-five-teeth.png"
    seed_page.locator("#view3d").screenshot(path=str(png))
    colours = Image.open(png).convert("RGB").getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 50  # shaded teeth, not an empty background
    assert elapsed <= 5.0 or os.environ.get("CI")  # warm worker; CI machines are shared
    # the full ring: start, see progress, cancel; the worker restarts for the next job
    seed_page.click("#cad-ring")
    wait_for(seed_page, "strainwave.job && strainwave.job.state === 'running'", 30)
    seed_page.click("#cad-job .cancel")
    wait_for(seed_page, "strainwave.job.state === 'cancelled'", 30)
    seed_page.screenshot(path=str(shots / "05-cancelled.png"), full_page=True)


def test_meshing_snapshot_view_follows_the_design_section_and_phase(seed_page, shots):
    wait_for(seed_page, "strainwave.snapshot && strainwave.snapshot.teeth > 3")
    n = seed_page.evaluate("document.getElementById('snapshot').data.length")
    assert n == seed_page.evaluate("strainwave.snapshot.teeth") + 2  # CS, FS teeth, major axis
    seed_page.locator("#snapshot").scroll_into_view_if_needed()
    seed_page.locator("#snapshot").screenshot(path=str(shots / "06-snapshot-section-5.png"))
    seed_page.select_option("#snap-section", "1")
    wait_for(seed_page, "strainwave.snapshot.section === 1")
    seed_page.locator("#snap-phase").fill("4")
    wait_for(seed_page, "strainwave.snapshot.phase === 4")
    assert seed_page.evaluate("strainwave.snapshot.wg_angle_deg") != 0
    seed_page.locator("#snapshot").screenshot(path=str(shots / "07-snapshot-section-1-phase-4.png"))


@pytest.mark.skipif(
    __import__("importlib").util.find_spec("skfem") is None, reason="needs the load extra"
)
def test_load_view_rates_the_design_with_progress_and_cancel(seed_page, shots):
    page = seed_page
    page.locator("#load-form").scroll_into_view_if_needed()
    page.fill("#l-load-torque_Nm", "-1")
    page.click("#load-run")
    wait_for(
        page,
        "() => document.querySelector('#load-form .field[data-key=\"load.torque_Nm\"] .error')"
        ".textContent.startsWith('load.torque_Nm: got -1 N*m')",
    )
    page.fill("#l-load-torque_Nm", "50, 100")
    page.click("#load-form details summary")
    page.fill("#l-load-curve_points", "4")
    page.click("#load-run")
    wait_for(page, "strainwave.job && strainwave.job.kind === 'load' && strainwave.job.done > 0")
    wait_for(page, "strainwave.load !== null && strainwave.job.state === 'done'", 180)
    rows = page.locator("#load-card tbody tr").count()
    assert rows >= 15
    card = page.evaluate("strainwave.load.card")
    assert card[0][0].startswith("rated-torque estimate") and card[4][0] == "K1"
    assert page.locator("#load-cases tbody tr").count() == 4  # 2 torques x spatial, planar
    page.locator("#load-results").screenshot(path=str(shots / "08-load-rating.png"))
    # cancel a second run
    page.click("#load-run")
    wait_for(page, "strainwave.job.state === 'running' && strainwave.job.done >= 1", 60)
    page.click("#load-job .cancel")
    wait_for(page, "strainwave.job.state === 'cancelled'", 60)


def test_load_inputs_survive_a_reload_and_go_into_the_design_file(site):
    """The load form's inputs are part of the page's state: in its URL (a reload or a shared
    link gives them back) and in the downloaded design file's [load] table."""
    ctx = _context(site)
    try:
        page = open_page(ctx, site["url"] + "/?example=seed-L80&load.phases=8")
        assert page.input_value("#l-load-phases") == "8"
        assert "load.phases=8" in page.url
        page.fill("#l-load-torque_Nm", "20, 50")
        wait_for(page, "location.search.includes('load.torque_Nm=20%2C+50')")
        href = page.get_attribute("#dl-design", "href")
        assert "load.torque_Nm=20%2C+50" in href and "load.phases=8" in href
        text = page.evaluate("async (h) => (await fetch(h)).text()", href)
        assert "[load]" in text and "torque_Nm = [20, 50]" in text and "phases = 8" in text
        page.reload()
        wait_for(page, "window.strainwave && strainwave.status === 'ok' && strainwave.designs >= 1")
        assert page.input_value("#l-load-torque_Nm") == "20, 50"
        assert page.input_value("#l-load-phases") == "8"
        assert page.errors == []  # type: ignore[attr-defined]
    finally:
        ctx.close()


def test_offline_no_request_leaves_loopback(site, seed_page):
    base = site["url"] + "/"
    assert site["requests"], "no request recorded"
    outside = [u for u in site["requests"] if not u.startswith((base, "data:", "blob:"))]
    assert outside == []
