"""reports/claims.md: each of the paper's claims, scored on its numbers and on ours
(maddpgx.analysis.claims scores them)."""

from __future__ import annotations

from maddpgx.analysis.claims import CLAIMS


def render_markdown(rows: list[dict[str, object]]) -> str:
    lines = [
        "# The paper's claims, on its numbers and on ours",
        "",
        "Rule: for a predator-side column lower prey counts are better, for a prey-side column higher are "
        "better, a tie counts as a win. *Improvement* is the count difference signed so that positive "
        "means the variant is better for its side: mean over rows (seeds), percentile-bootstrap 95 % "
        "interval, and P(better) = P(a run of the variant beats a run of the baseline), "
        "Mann–Whitney U / (n·m), ties half. The paper gives none of these; its rows are treated as seeds.",
        "",
    ]
    unscored = [claim.key for claim in CLAIMS if not any(r["claim"] == claim.key for r in rows)]
    if unscored:
        lines += [f"*Not scored: {', '.join(unscored)} (no table holds every configuration they compare).*", ""]
    for claim in CLAIMS:
        mine = [r for r in rows if r["claim"] == claim.key]
        if not mine:
            continue
        lines += [f"## {claim.key}. {claim.statement}", ""]
        if claim.note:
            lines += [f"*{claim.note}*", ""]
        lines += [
            "| table | paper states | rule on paper's numbers (verdict) | rule on ours | verdict on ours |",
            "|---|---|---|---|---|",
        ]
        for r in mine:
            lines.append(
                f"| {r['table']} | {r['paper_states'] or '—'} | {r['paper_rule']} ({r['paper_verdict']}) "
                f"| {r['ours_rule']} | {r['ours_verdict']} |"
            )
        lines += [
            "",
            "| table | comparison | ours: mean improvement [95 % CI]; P(better) | paper: same |",
            "|---|---|---|---|",
        ]
        for r in mine:
            for c in r["comparisons"]:  # type: ignore[union-attr]
                lines.append(f"| {r['table']} | {c['comparison']} | {c['ours_text']} | {c['paper_text']} |")
        lines.append("")
    return "\n".join(lines)
