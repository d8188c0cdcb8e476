"""`snakemake --report` of a finished reduced run, opened in headless Chromium.

The report comes from the end-to-end run of tests/test_workflow.py (it builds the
report of its fresh clone, see tests/_report.py); run alone, this test uses the finished
run of config/ci.yaml in $RINGSIM_REPORT_WORKDIR, or makes its own first (minutes).
Chromium is Debian's ``chromium``: installed here with apt-get when missing and allowed
(root), else the Chromium test is skipped, saying so.
"""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from _report import (
    BUILT,
    REPORT_FIGURES,
    REPORT_PAGES,
    REPORT_SECTIONS,
    build_report,
    decode_data_uri,
)

REPO = Path(__file__).resolve().parents[1]


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    if os.geteuid() == 0 and shutil.which("apt-get"):
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        for cmd in (
            ["apt-get", "update", "-qq"],
            ["apt-get", "install", "-y", "-qq", "--no-install-recommends", "chromium"],
        ):
            subprocess.run(cmd, env=env, capture_output=True, timeout=900)
        return shutil.which("chromium")
    return None


def _headless(chromium: str, *args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [
            chromium,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-dev-shm-usage",
            "--virtual-time-budget=8000",
            *args,
        ],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


#: the whole reduced workflow runs once for this module (end to end)
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> dict:
    if BUILT:
        return BUILT[-1]
    snake = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile")]
    snake += ["--configfile", str(REPO / "config" / "ci.yaml")]
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    done = os.environ.get("RINGSIM_REPORT_WORKDIR")  # a finished run of config/ci.yaml
    if done:
        return build_report(snake, Path(done), tmp_path_factory.mktemp("report"), env=env)
    work = tmp_path_factory.mktemp("report-run")
    res = subprocess.run(
        [*snake, "--cores", "2"], cwd=work, env=env, capture_output=True, text=True, timeout=2700
    )
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    return build_report(snake, work, work / "report", env=env)


def _results(html: str) -> tuple[dict, dict]:
    """The report's embedded results {path: entry} and categories {cat: {sub: [paths]}}."""
    found = {}
    for name in ("results", "categories"):
        m = re.search(rf"^\s*var {name} = (\{{.*\}});\s*$", html, re.MULTILINE)
        assert m, f"no 'var {name}' in the report"
        found[name] = json.loads(m.group(1))
    return found["results"], found["categories"]


def test_report_holds_every_figure_and_table(report):
    html = report["html"].read_text()
    results, categories = _results(html)
    by_name = {Path(path).name: entry for path, entry in results.items()}
    missing = [n for n in REPORT_FIGURES + REPORT_PAGES if n not in by_name]
    assert not missing, (missing, sorted(by_name))
    # grouped by the paper's sections, figures and tables apart
    cats = sorted(categories)
    assert len(cats) == len(REPORT_SECTIONS), cats
    for prefix, cat in zip(REPORT_SECTIONS, cats, strict=True):
        assert cat.startswith(prefix), (prefix, cat)
    assert "Tables" in categories[cats[1]] and "Figures" in categories[cats[1]]

    from PIL import Image

    for name in REPORT_FIGURES:
        entry = by_name[name]
        assert entry["mime_type"] == "image/png", name
        with Image.open(io.BytesIO(decode_data_uri(entry["data_uri"]))) as im:
            assert im.width >= 400 and im.height >= 200, (name, im.size)
        # the caption says what it shows, and from which config and commit
        caption = entry["caption"]
        assert "config/ci.yaml" in caption and "NOT paper quality" in caption, (name, caption)
        assert re.search(r"git commit [0-9a-f]{7,}", caption), (name, caption)
    for name in REPORT_PAGES:
        entry = by_name[name]
        assert entry["mime_type"] == "text/html", name
        page = decode_data_uri(entry["data_uri"]).decode()
        if name == "waves.html":
            assert "data:image/gif;base64," in page
        else:
            assert page.count("<tr>") >= 3, name
        assert "config/ci.yaml" in entry["caption"], (name, entry["caption"])
    comparison = decode_data_uri(by_name["table1_comparison.html"]["data_uri"]).decode()
    assert "<th>published</th>" in comparison and "<th>reproduced</th>" in comparison


def test_report_zip_holds_the_same(report):
    with zipfile.ZipFile(report["zip"]) as zf:
        names = zf.namelist()
    assert any(n.endswith("report.html") for n in names), names[:20]
    for name in REPORT_FIGURES + REPORT_PAGES:
        assert any(n.endswith("/" + name) for n in names), (name, names[:40])


def test_report_in_headless_chromium(report, tmp_path):
    chromium = _chromium()
    if chromium is None:
        pytest.skip("no chromium (Debian package 'chromium'), and no root/apt-get to install it")
    url = report["html"].resolve().as_uri()
    dom = _headless(chromium, "--dump-dom", url)
    assert dom.returncode == 0, dom.stderr[-2000:]
    rendered = dom.stdout
    # the app has rendered its menu: one entry per paper section
    for prefix in REPORT_SECTIONS:
        assert re.search(rf"<span>{re.escape(prefix)}[^<]*</span>", rendered), prefix
    shot = tmp_path / "report.png"
    res = _headless(chromium, "--window-size=1400,900", f"--screenshot={shot}", url)
    assert res.returncode == 0 and shot.is_file(), res.stderr[-2000:]
    from PIL import Image

    with Image.open(shot) as im:
        assert im.size == (1400, 900)
        colours = im.convert("RGB").getcolors(maxcolors=1 << 16)
        assert colours is None or len(colours) > 20, "a blank screenshot"
    # the table pages and the animation page, as the report's viewer shows them
    results, _ = _results(report["html"].read_text())
    by_name = {Path(path).name: entry for path, entry in results.items()}
    for name in ("table1_comparison.html", "waves.html"):
        page = tmp_path / name
        page.write_bytes(decode_data_uri(by_name[name]["data_uri"]))
        dom = _headless(chromium, "--dump-dom", page.as_uri())
        assert dom.returncode == 0, dom.stderr[-2000:]
        if name == "waves.html":
            assert re.search(r"<img id=\"waves\"[^>]*src=\"data:image/gif", dom.stdout)
        else:
            assert dom.stdout.count("<td") > 50, dom.stdout[:2000]
        res = _headless(
            chromium, "--window-size=1200,800", f"--screenshot={tmp_path / name}.png", page.as_uri()
        )
        assert (tmp_path / f"{name}.png").is_file(), res.stderr[-2000:]
    print(f"report screenshots in {tmp_path}")
