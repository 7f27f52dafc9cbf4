#!/usr/bin/env python3
"""Makespan of a study over K ranks of pois-mpi study (docs/performance.md, "Studies over
MPI ranks").

Each rank runs one run at a time; rank 0 hands out the runs longest expected first
(framework/campaign/cost_model.hpp), so the model is the LPT (longest processing time
first) list schedule of the runs' CPU costs on K identical ranks. Its makespan is within
4/3 of the optimum and never below max(longest run, total / K).

    python3 tests/benchmarks/study_makespan_model.py              # the paper's linear study
    python3 tests/benchmarks/study_makespan_model.py --study DIR  # a study directory's cost.csv

Without --study the costs are the linear study's measured CPU seconds (docs/reproduction.md,
"Cost": per figure the runs, the CPU seconds and PPO's share), each run of a curve taken at
its curve's mean.
"""
import argparse
import csv
import heapq
import os
import sys

# figure: (runs, CPU s of the figure, CPU s of its PPO curve); 4 curves each, seeds = runs / 4.
PAPER_LINEAR = {
    "cartpole": (40, 3538, 2431),
    "inverted-pendulum": (20, 1584, 1296),
    "mountain-car": (40, 5122, 1566),
    "acrobot": (20, 3553, 1705),
    "double-inverted-pendulum-mujoco": (20, 5713, 2991),
    "double-inverted-pendulum-box2d": (20, 2237, 1504),
    "swimmer": (20, 11151, 2889),
}


def paper_costs():
    costs = []
    for runs, cpu, ppo in PAPER_LINEAR.values():
        seeds = runs // 4
        costs += [ppo / seeds] * seeds
        costs += [(cpu - ppo) / (runs - seeds)] * (runs - seeds)
    return costs


def study_costs(directory):
    """CPU seconds (user + system) of every run directory's cost.csv under DIR."""
    costs = []
    for root, _, files in os.walk(directory):
        if "cost.csv" in files:
            with open(os.path.join(root, "cost.csv"), newline="") as f:
                costs.append(sum(float(r["user_s"]) + float(r["system_s"]) for r in csv.DictReader(f)))
    return costs


def lpt_makespan(costs, k):
    ranks = [0.0] * k
    heapq.heapify(ranks)
    for c in sorted(costs, reverse=True):
        heapq.heappush(ranks, heapq.heappop(ranks) + c)
    return max(ranks)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--study", help="a study directory whose runs have cost.csv")
    p.add_argument("--ranks", default="1,2,4,8,16,32,48,64,128,180")
    a = p.parse_args()
    costs = study_costs(a.study) if a.study else paper_costs()
    if not costs:
        sys.exit("no cost.csv under " + a.study)
    total, longest = sum(costs), max(costs)
    print(f"{len(costs)} runs, {total:.0f} CPU s ({total / 3600:.2f} h), longest run {longest:.0f} s")
    print("| ranks | makespan (LPT) | lower bound | speed-up | efficiency |")
    print("|---|---|---|---|---|")
    for k in (int(x) for x in a.ranks.split(",")):
        m = lpt_makespan(costs, k)
        bound = max(longest, total / k)
        print(f"| {k} | {m:.0f} s ({m / 3600:.2f} h) | {bound:.0f} s | {total / m:.1f} | {total / m / k:.0%} |")


if __name__ == "__main__":
    main()
