#!/usr/bin/env python3
"""Scaling model of pois-mpi runs on K nodes of c cores (one rank per node, c threads),
docs/performance.md "MPI runs: many nodes, on paper". Inputs are the measured per-step and
per-phase costs (docs/performance.md) and the per-iteration messages of the code
(framework/sampling/sampler.cpp exchange, framework/distributed/communicator.cpp agree,
ParallelPolicy::backward's ordered_sum, APoisSurrogate::gather_episodes):

  usage: python3 tests/benchmarks/mpi_scaling_model.py
"""
import math

N = 100  # episodes per batch
BLOCKS = min(N, 64)  # distributed/batch_layout.hpp


def block_start(b):
    return N * b // BLOCKS


def rank_blocks(r, k):
    return BLOCKS * r // k, BLOCKS * (r + 1) // k


def sampling_time(k, c, t_episode):
    """Slowest rank: its episodes (whole blocks) spread over its c threads one at a time."""
    worst = 0
    for r in range(k):
        b0, b1 = rank_blocks(r, k)
        n = block_start(b1) - block_start(b0)
        worst = max(worst, math.ceil(n / c) if n else 0)
    return worst * t_episode


def chunk_time(k, c, t_chunk):
    """A-POIS offline phase: each block is one chunk here (<= 2 episodes x 500 columns
    <= 2048), a rank's chunks spread over its threads."""
    worst = 0
    for r in range(k):
        b0, b1 = rank_blocks(r, k)
        worst = max(worst, math.ceil((b1 - b0) / c))
    return worst * t_chunk


def collective(k, alpha):
    return math.ceil(math.log2(k)) * alpha if k > 1 else 0.0


def allgather(k, alpha, beta, total_bytes):
    if k == 1:
        return 0.0
    return 2 * collective(k, alpha) + total_bytes * (k - 1) / k * beta  # counts, then data


def chain(k, alpha, beta, nbytes):
    if k == 1:
        return 0.0
    return (k - 1) * (alpha + nbytes * beta) + collective(k, alpha) + math.ceil(math.log2(k)) * nbytes * beta


def agreements(k, alpha):
    return 3 * allgather(k, alpha, 0.0, 64 * k)  # stop, sampling, update: a few bytes each


WORKLOADS = {
    # name: per-episode sampling s, per-episode bytes exchanged, serial offline s,
    #       parallel offline (s on one core), evaluations, backwards, parameters
    "Box2D Cart-Pole P-POIS": dict(t_episode=500 * 1.05e-6, episode_bytes=8 * (4 + 5), serial=2e-4,
                                   offline=0.0, evaluations=0, backwards=0, params=0),
    "Swimmer P-POIS": dict(t_episode=500 * 121.8e-6, episode_bytes=8 * 32, serial=2e-4,
                           offline=0.0, evaluations=0, backwards=0, params=0),
    "Box2D Cart-Pole deep A-POIS": dict(t_episode=0.39 / N, episode_bytes=8 * 4, serial=0.0, offline=5.79,
                                        evaluations=201, backwards=60, params=6852),
}

NETWORKS = {"InfiniBand HDR (1.5 us, 12.5 GB/s)": (1.5e-6, 1 / 12.5e9),
            "10 Gb Ethernet (25 us, 1.1 GB/s)": (25e-6, 1 / 1.1e9)}


def iteration(w, k, c, alpha, beta):
    sample = sampling_time(k, c, w["t_episode"])
    comm = agreements(k, alpha) + allgather(k, alpha, beta, N * w["episode_bytes"])
    offline = w["serial"]
    if w["offline"]:
        offline += chunk_time(k, c, w["offline"] / BLOCKS)
        comm += w["evaluations"] * allgather(k, alpha, beta, 16 * N)  # log-weights and divergences
        comm += w["backwards"] * chain(k, alpha, beta, 8 * w["params"])
    return sample + offline + comm, comm


def main():
    nodes = [1, 2, 4, 8, 16, 32, 64]
    cores = [2, 8, 64]
    for name, w in WORKLOADS.items():
        for net, (alpha, beta) in NETWORKS.items():
            t1, _ = iteration(w, 1, 1, alpha, beta)
            print(f"\n{name}, {net}: one core {t1 * 1e3:.1f} ms per iteration")
            print("| nodes | " + " | ".join(f"{c} cores: speed-up (comm share)" for c in cores) + " |")
            print("|---|" + "---|" * len(cores))
            for k in nodes:
                cells = []
                for c in cores:
                    t, comm = iteration(w, k, c, alpha, beta)
                    cells.append(f"{t1 / t:.1f}x ({100 * comm / t:.0f}%)")
                print(f"| {k} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
