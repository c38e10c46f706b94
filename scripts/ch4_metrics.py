"""Chapter 4 (metrics): Figs. 36 and 38, Table 17 (ARC weights), Table 16 (standards).

python scripts/ch4_metrics.py --out results/ch4
"""

from _common import Report, parse

from ridecomfort_mj.plotting import standards as plots


def main(out, quick=False):
    rep = Report(out, "Chapter 4 — comfort metrics and ARC")
    rep.figure(
        plots.weighting_figure(),
        "fig36_iso_weightings.png",
        "Fig. 36: ISO 2631-1 frequency weightings (analog definitions)",
    )
    rep.figure(
        plots.weighting_figure(("Wk", "Wb", "Wd"), ("iso", "bs6841", "dissertation")),
        "fig38_iso_vs_bs6841.png",
        "Fig. 38: ISO 2631-1 vs BS 6841 (and the spec's Eq. 74/76 forms)",
    )
    import json

    from ridecomfort_mj.cli import main as cli

    dur = "3" if quick else "10"
    wdir, sdir = out / "weights", out / "standards"
    assert (
        cli(
            [
                "study",
                "weights",
                "--runs",
                "4" if quick else "100",
                "--duration",
                dur,
                "--out",
                str(wdir),
                "--no-progress",
            ]
        )
        == 0
    )
    w = json.loads((wdir / "weights.json").read_text())
    for term, m, sd, cv in zip(w["terms"], w["mean"], w["std"], w["cv_pct"]):
        rep.compare(
            f"Table 17 weight {term}: mean / std / CV",
            "[withheld]",
            f"{m:.3g} / {sd:.3g} / {cv:.0f} %",
        )
    for png in sorted(wdir.glob("*.png")):
        rep.parts.append(f"![weights]({wdir.name}/{png.name})\n")
    assert (
        cli(
            [
                "study",
                "standards",
                "--runs",
                "2" if quick else "20",
                "--duration",
                dur,
                "--out",
                str(sdir),
                "--no-progress",
            ]
        )
        == 0
    )
    rep.text(
        "## Table 16 (standards at each one's threshold of discomfort)\n\n"
        + (sdir / "standards.md").read_text()
    )
    return rep.write()


if __name__ == "__main__":
    a = parse(__doc__, "results/ch4")
    print(main(a.out, a.quick))
