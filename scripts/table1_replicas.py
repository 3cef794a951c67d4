#!/usr/bin/python3
"""Table 1 with 8 seeds a point: per run, the pooled means with errors from the seeds' scatter
and the ratio of that scatter to the errors the runs quote, from a sweep's replicas.csv:
    ./build/shaker sweep scenes/table1.toml -j 2 --set sweep.replicas=8 --out out/table1_replicas
    /usr/bin/python3 scripts/table1_replicas.py out/table1_replicas docs/results/table1_replicas.md
It rewrites the file above its marker line and keeps what follows (the notes on the table)."""
import contextlib, csv, io, math, os, sys

MARKER = "<!-- scripts/table1_replicas.py rewrites what is above this line and keeps what follows -->"


def with_error(value, error):
    if not error or error <= 0:
        return f"{value:.6g}"
    digits = max(0, 1 - int(math.floor(math.log10(error))))
    return f"{value:.{digits}f} ± {error:.{digits}f}"


def table(folder):
    rows = list(csv.DictReader(open(os.path.join(folder, "replicas.csv"))))
    points = {r["label"]: r for r in csv.DictReader(open(os.path.join(folder, "sweep.csv")))}
    by_run = {}
    for r in rows:
        by_run.setdefault(r["state"], {})[r["quantity"]] = r
    runs = sorted(by_run, key=lambda s: int(s[3:]))
    print("# Table 1 with 8 seeds a point: replica errors against the runs' own\n")
    print("Made with `./build/shaker sweep scenes/table1.toml -j 2 --set sweep.replicas=8` (Table 1's schedule,")
    print("seeds 1-8 per run) and `scripts/table1_replicas.py`. Per run: E* and Gamma pooled over the seeds that")
    print("reported a mean, with errors from their scatter / sqrt(seeds); seed 1's own result (the run of")
    print("[table1.md](table1.md)); and for E*, Gamma and E_xx* the ratio of the seeds' scatter to the mean error")
    print("they quote, with its 95% interval (7 degrees of freedom: a ratio is known to about ±50%). A ratio whose")
    print("interval lies above 1 marks a state where one run's errors are too small (docs/model.md, \"Replicas\").\n")
    print("| run | N | λ | ρ | seeds | E* (8 seeds) | E* (seed 1) | ratio E* | Γ (8 seeds) | ratio Γ | ratio E_xx* |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    above = []
    for run in runs:
        q = by_run[run]
        seed1 = points.get(f"{run},seed=1")
        first = with_error(float(seed1["E"]), float(seed1["E_err"])) if seed1 and seed1["E"] else "—"
        n, lam, rho = (seed1["N"], seed1["lambda"], seed1["rho"]) if seed1 else ("", "", "")
        def ratio(k):
            r = q[k]
            return f"{float(r['ratio']):.2f} ({float(r['ratio_low']):.2f}-{float(r['ratio_high']):.2f})"
        for k in ("E", "Gamma", "E_xx"):
            if float(q[k]["ratio_low"]) > 1:
                above.append((run, k))
        E, G = q["E"], q["Gamma"]
        print(f"| {run} | {n} | {lam} | {rho} | {E['replicas']} | {with_error(float(E['mean']), float(E['error']))} | {first} | "
              f"{ratio('E')} | {with_error(float(G['mean']), float(G['error']))} | {ratio('Gamma')} | {ratio('E_xx')} |")
    print()
    runs_above = sorted({r for r, _ in above}, key=lambda s: int(s[3:]))
    print(f"Ratios whose 95% interval lies above 1: {len(above)} of {3 * len(runs)}, in "
          f"{', '.join(runs_above) if runs_above else 'no run'}. With 27 runs x 3 ratios, about 2 would do so by chance"
          " at honest errors (2.5% each).")


def main(folder, path):
    kept = ""
    if os.path.exists(path):
        text = open(path).read()
        if MARKER in text:
            kept = text[text.index(MARKER) + len(MARKER):]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        table(folder)
    open(path, "w").write(out.getvalue() + "\n" + MARKER + (kept if kept else "\n"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
