"""The markdown report of a mutation run: score per module, survivors with their diffs, equivalents."""
from __future__ import annotations

KILLED = ("killed", "caught by type check", "timeout")   # a timeout is a mutant the tests did not let pass


def _import_time(key: str, import_time: dict) -> bool:
    return any(key.startswith(f + "__mutmut_") for f in import_time)


def score(status: dict, equivalent: dict, import_time: dict | None = None) -> dict:
    """Counts of one module's mutants and the share killed of the non-equivalent ones (mutants of
    import-time functions are left out: no test can reach them)."""
    imp = [k for k in status if _import_time(k, import_time or {})]
    keys = [k for k in status if k not in imp]
    eq = [k for k in keys if k in equivalent]
    killed = [k for k in keys if status[k] in KILLED and k not in eq]
    survived = [k for k in keys if status[k] not in KILLED and k not in eq]
    n = len(keys) - len(eq)
    return {"total": len(keys), "equivalent": len(eq), "killed": len(killed), "survived": survived, "import": imp,
            "score": (len(killed) / n) if n else 1.0}


def _section(title: str, res: dict, equivalent: dict, import_time: dict) -> list[str]:
    status = {**res["mutmut"]["status"], **res["constants"]["status"]} if "mutmut" in res else res["status"]
    diffs = {**res["mutmut"]["diffs"], **res["constants"]["diffs"]} if "mutmut" in res else res["diffs"]
    s = score(status, equivalent, import_time)
    out = [f"### {title}", "", f"{s['killed']} of {s['total'] - s['equivalent']} non-equivalent mutants killed "
           f"(**{100 * s['score']:.1f} %**); {s['equivalent']} equivalent.", ""]
    again = res.get("mutmut", {}).get("rechecked", {})
    if again:
        killed = sorted(k.rsplit(".", 1)[-1] for k, v in again.items() if v in KILLED)
        out += [f"{len(again)} survivors of the run were run again against tests added after it "
                f"(`--recheck`): {len(killed)} killed ({', '.join(killed) or 'none'}).", ""]
    not_run = res.get("mutmut", {}).get("not_run")
    if not_run:
        out += [f"A partial run: {not_run} mutants were not run when it was stopped (the slowest by mutmut's "
                "estimate; the score is over those run), and no constants pass.", ""]
    if s["import"]:
        funcs = sorted({k.rsplit("__mutmut_", 1)[0] for k in s["import"]})
        out += [f"Left out, import-time code ({len(s['import'])} mutants): "
                + "; ".join(f"`{f}`: {import_time[f]}" for f in funcs), ""]
    if s["survived"]:
        out += ["Survivors:", ""]
        for k in s["survived"]:
            out += [f"- `{k}` ({status[k]})", "", "  ```diff"] + [f"  {l}" for l in diffs.get(k, "").splitlines()]
            out += ["  ```", ""]
    eq = [k for k in status if k in equivalent]
    if eq:
        out += ["Equivalent:", ""] + [f"- `{k}`: {equivalent[k]}" for k in eq] + [""]
    return out


def markdown(results: dict, equivalent: dict, header: list[str], import_time: dict | None = None) -> str:
    """The whole report: a summary table, then one section per module (and one for the C model)."""
    rows = ["| module | mutants | equivalent | killed | survived | score | wall s | CPU s |",
            "|---|---|---|---|---|---|---|---|"]
    sections = []
    for name, res in sorted(results.items()):
        status = {**res["mutmut"]["status"], **res["constants"]["status"]} if "mutmut" in res else res["status"]
        s = score(status, equivalent, import_time)
        secs = sum(res["seconds"].values()) if isinstance(res.get("seconds"), dict) else 0.0
        cpu = sum(res["cpu_seconds"].values()) if isinstance(res.get("cpu_seconds"), dict) else None
        rows.append(f"| `{name}` | {s['total']} | {s['equivalent']} | {s['killed']} | {len(s['survived'])} | "
                    f"{100 * s['score']:.1f} %{' (partial)' if res.get('partial') else ''} | {secs:.0f} | {'-' if cpu is None else f'{cpu:.0f}'} |")
        sections += _section(f"`{name}`", res, equivalent, import_time or {})
    return "\n".join(header + ["", "## Scores", ""] + rows + ["", "## Per module", ""] + sections) + "\n"
