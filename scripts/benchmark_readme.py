#!/usr/bin/env python3
"""Prints the README's benchmark verdict section from a benchmark folder's
design.json, verdicts.json and leaderboard.json (docs/benchmark/ for the
shipped run), between the markers tests/readme_benchmark_test.cpp reads.
Usage: benchmark_readme.py DIR [OUT] (OUT: write there instead of stdout)"""
import json
import sys


def g3(v):
    return "%.3g" % v


def words(design, verdicts, board, proposed, baselines):
    """The verdict in sentences, from the same files as the tables."""
    overall = {c["baseline"]: c for c in verdicts["comparisons"] if c["task"] == "overall"}
    phrase = {"better": "better than %s", "worse": "worse than %s"}
    parts = [phrase.get(overall[b]["verdict"], "not distinguishable from %s") % b for b in baselines]
    robust = [b for b in baselines if overall[b]["tuning"] != "not robust to tuning"]
    spread = next(r["tuning_spread"] for r in board["rows"] if r["controller"] == proposed and r["task"] == "overall")
    claims = []
    for r in verdicts["claims"]["results"]:
        e = r.get("entries", [])
        n = {k: sum(1 for x in e if x["outcome"] == k) for k in ("holds", "contradicted")}
        if e and r["verdict"] not in ("holds", "does not hold"):
            claims.append("%s %s (holds in %d, contradicted in %d of %d entries)" %
                          (r["id"], r["verdict"], n["holds"], n["contradicted"], len(e)))
        else:
            claims.append("%s %s" % (r["id"], r["verdict"]))
    return ("In words: overall, %s is %s. Overall verdicts that are the same under every tuning seed's gains: %s. "
            "%s's overall held-out median score ranges from %s to %s over its tuning seeds. The paper's claims on "
            "held-out draws (each judged per task and measure: the entries of verdicts.json `claims`): %s." %
            (proposed, ", ".join(parts), ", ".join(robust) if robust else "none", proposed, g3(spread["min"]),
             g3(spread["max"]), "; ".join(claims)))


def main(d, out_path=None):
    design = json.load(open(d + "/design.json"))
    verdicts = json.load(open(d + "/verdicts.json"))
    board = json.load(open(d + "/leaderboard.json"))
    proposed = design["proposed"]
    baselines = [c for c in design["controllers"] if c != proposed]
    tasks = [t["name"] for t in design["tasks"]] + ["overall"]
    cell = {}
    for c in verdicts["comparisons"]:
        v = {"better": "better", "worse": "worse"}.get(c["verdict"], "n.d.")
        mark = " *" if c["tuning"] == "not robust to tuning" else ""
        cell[(c["baseline"], c["task"])] = "%s%s (%s)" % (v, mark, g3(c["median_difference"]["estimate"]))
    p = design["profile"]
    out = ["<!-- benchmark-verdict:begin -->",
           "`usvbench benchmark suites/paper.json` on this machine (profile `%s`): %d tasks, %d controllers, "
           "each tuned from %d tuning seeds at budget %d on %d training draws per task, then %d held-out draws "
           "per task (horizons x %s). Files: [docs/benchmark/](docs/benchmark/)." %
           (p["name"], len(design["tasks"]), len(design["controllers"]), len(design["tuning_seeds"]),
            design["budget"], p["train_draws"], design["tasks"][0]["heldout"]["draws"], g3(p["horizon_scale"])),
           "",
           "| baseline | " + " | ".join(tasks) + " |",
           "| --- |" + " --- |" * len(tasks)]
    for b in baselines:
        out.append("| %s | " % b + " | ".join(cell[(b, t)] for t in tasks) + " |")
    out += ["",
            "Each cell: %s against the baseline at alpha %s (Wilcoxon signed-rank, Holm over the %d comparisons), "
            "better / worse / n.d. (not distinguishable), and the median paired score difference (%s minus "
            "baseline, negative favours %s); * marks a verdict that differs between the tuning seeds' gains "
            "(not robust to tuning)." % (proposed, g3(verdicts["alpha"]), design["family"]["size"], proposed, proposed),
            "",
            "| controller | overall median score | over tuning seeds (min - max) | P(rank 1) |",
            "| --- | --- | --- | --- |"]
    for r in board["rows"]:
        if r["task"] != "overall":
            continue
        s = r["tuning_spread"]
        out.append("| %s | %s | %s - %s | %.2f |" % (r["controller"], g3(r["median_score"]["estimate"]), g3(s["min"]),
                                                      g3(s["max"]), r["p_rank1"]))
    out += ["", words(design, verdicts, board, proposed, baselines)]
    out.append("<!-- benchmark-verdict:end -->")
    text = "\n".join(out) + "\n"
    if out_path:
        with open(out_path, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
