"""A product table (CSV with '#' provenance/notes lines) as an HTML page for the report.

    python report_table.py figures/table1_comparison.csv --out results/report/table1_comparison.html

The page holds the table's comment lines (what it is, config, commits, units, criteria)
above the table itself; numbers are shown with 4 significant digits (the CSV keeps
them all), a ``meets_criterion`` column is coloured (green: met, red: not).
"""

from __future__ import annotations

import argparse
import csv
import html
import io
from pathlib import Path

STYLE = """
body { font: 13px/1.4 sans-serif; margin: 12px; color: #222; background: #fff; }
h1 { font-size: 16px; }
ul.notes { color: #444; font-size: 12px; padding-left: 18px; }
table { border-collapse: collapse; font-size: 12px; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; white-space: nowrap; }
th { background: #eee; position: sticky; top: 0; }
td.text { text-align: left; }
td.ok { background: #dff0d8; }
td.bad { background: #f2dede; }
"""


def cell(value: str, column: str) -> str:
    cls = ""
    shown = value
    try:
        number = float(value)
        if value.strip().lower() not in ("nan", "inf", "-inf") and not value.isdigit():
            shown = f"{number:.4g}"
    except ValueError:
        cls = "text"
    if column == "meets_criterion" and value:
        cls = "ok" if value.strip().lower() in ("true", "1", "yes") else "bad"
    attr = f' class="{cls}"' if cls else ""
    return f"<td{attr}>{html.escape(shown)}</td>"


def render(text: str, title: str) -> str:
    notes = [ln[1:].strip() for ln in text.splitlines() if ln.startswith("#")]
    body = "\n".join(ln for ln in text.splitlines() if ln and not ln.startswith("#"))
    rows = list(csv.reader(io.StringIO(body)))
    if not rows:
        raise SystemExit("the table has no header row")
    header, data = rows[0], rows[1:]
    out = [
        "<!DOCTYPE html>",
        f"<html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
        f"<style>{STYLE}</style></head><body>",
        f"<h1>{html.escape(notes[0] if notes else title)}</h1>",
        "<ul class='notes'>",
        *[f"<li>{html.escape(n)}</li>" for n in notes[1:]],
        "</ul>",
        f"<table id='{html.escape(title)}'>",
        "<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>",
    ]
    for row in data:
        row = row + [""] * (len(header) - len(row))
        cells = "".join(cell(v, c) for v, c in zip(row, header, strict=False))
        out.append(f"<tr>{cells}</tr>")
    out += ["</table>", f"<p>{len(data)} rows.</p>", "</body></html>", ""]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table", help="CSV product")
    parser.add_argument("--out", required=True, help="HTML page")
    args = parser.parse_args(argv)
    src = Path(args.table)
    page = render(src.read_text(), src.stem)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(page)
    print(f"wrote {out} from {src}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
