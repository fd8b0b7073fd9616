"""The page in a real browser: Debian's chromium, headless, driven by playwright (no browser download). Against
real processes (router, a pendulum worker stepped by a client, a real trainer publishing its progress), the page
shows the live worker with a rising step count, its frame, a training curve and the rollout's sentences; a reload
starts it over. The
screenshot goes to LF_DASHBOARD_SCREENSHOT when set (the README's picture), else to the test's folder."""

from __future__ import annotations

import os
import shutil
import threading
from pathlib import Path

import pytest
from linguafluid.dashboard.app import CONTENT_SECURITY_POLICY
from linguafluid.trainer.train import TrainOptions, train
from playwright.sync_api import sync_playwright

from tests.conftest import wait_until
from tests.dashboard.services import stepping, topology
from tests.trainer.tiny import tiny_config

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
WAIT_MS = 60_000


def chromium() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        pytest.fail("Debian's chromium is needed for the browser tests: `make setup` installs it (apt-get)")
    return path


# [the axis title's box or null, its tick labels' boxes] in the first run's plot, at one instant
MEASURE_TITLE_AND_TICKS = """([title, ticks]) => {
    const run = document.querySelector('.run');
    const extent = (element) => { const r = element.getBoundingClientRect(); return {x: r.x, width: r.width}; };
    const box = run.querySelector(title);
    return [box ? extent(box) : null, [...run.querySelectorAll(ticks)].map(extent)];
}"""


def test_page_shows_live_worker_frame_curve_and_sentences(tmp_path: Path, embedder_url: str) -> None:
    with topology() as stack:
        stack.start_worker("w-browser")
        wait_until(lambda: stack.worker("w-browser") is not None, 60, "the worker on the dashboard")
        options = TrainOptions(
            config_path=tiny_config(CONFIGS / "pendulum.yaml", tmp_path, n_steps=128),
            reward="semantic",
            embedder_url=embedder_url,
            timesteps=1024,
            local=True,
            connect=[stack.router],
            runs_dir=tmp_path / "runs",
            progress_bar=False,
        )
        trainer = threading.Thread(target=train, args=(options,), daemon=True)
        with stepping(stack.router), sync_playwright() as playwright:
            trainer.start()
            browser = playwright.chromium.launch(executable_path=chromium(), args=["--no-sandbox"])
            try:
                page = browser.new_page(viewport={"width": 1280, "height": 900})
                console: list[str] = []
                page.on("console", lambda message: console.append(message.text))
                response = page.goto(stack.url)
                assert response is not None and response.headers["content-security-policy"] == CONTENT_SECURITY_POLICY
                worker = '[data-worker="w-browser"]'
                page.wait_for_function(f"() => +document.querySelector('{worker}')?.dataset.steps > 0", timeout=WAIT_MS)
                first = int(page.get_attribute(worker, "data-steps") or 0)
                page.wait_for_function(
                    f"() => +document.querySelector('{worker}').dataset.steps > {first}", timeout=WAIT_MS
                )
                page.wait_for_function(
                    f"() => document.querySelector('{worker} img')?.naturalWidth > 0", timeout=WAIT_MS
                )
                page.wait_for_function(
                    "() => +document.querySelector('.run')?.dataset.points >= 2"
                    " && document.querySelectorAll('.run .scatterlayer .trace').length >= 1",
                    timeout=WAIT_MS,
                )
                assert page.locator(".run .title").first.inner_text().startswith("pendulum")
                # each axis title stands clear of its tick labels (the cosine's once overlapped its ticks)
                for title, ticks in ((".g-ytitle", ".ytick text"), (".g-y2title", ".y2tick text")):
                    # measured in one go: the plot redraws as points arrive, which detaches the old tick elements
                    box, others = page.evaluate(MEASURE_TITLE_AND_TICKS, [title, ticks])
                    assert box is not None and others, (title, box, others)
                    for other in others:
                        apart = box["x"] >= other["x"] + other["width"] or other["x"] >= box["x"] + box["width"]
                        assert apart, (title, box, other)
                page.wait_for_function("() => document.querySelectorAll('#sentences tbody tr').length > 0")
                assert page.locator("#sentences tbody tr td").nth(1).inner_text().startswith("The ")
                # the page works under its own policy: nothing it needs was blocked
                assert not [line for line in console if "Content Security Policy" in line], console
                trainer.join(timeout=120)
                shot = Path(os.environ.get("LF_DASHBOARD_SCREENSHOT") or tmp_path / "dashboard.png")
                page.screenshot(path=str(shot), full_page=True)
                assert shot.stat().st_size > 10_000
                # a reloaded tab starts from a fresh snapshot: the worker and the curve are back
                page.reload()
                page.wait_for_function(f"() => +document.querySelector('{worker}')?.dataset.steps > {first}")
                page.wait_for_function("() => +document.querySelector('.run')?.dataset.points >= 2")
            finally:
                browser.close()
