#!/usr/bin/env python3
"""pois's deep-policy surrogate evaluation against PyTorch's, in one run (docs/performance.md).

The same network as the Cart-Pole deep policy (4-100-50-25-1, tanh hidden layers, inputs
clipped to [-5, 5]) over T = 50 000 states on one thread:
  forward           the network over the batch (what an offline-phase evaluation costs)
  forward+backward  the same and the gradient of sum_t u_t . out_t with respect to every weight
PyTorch runs in float64 and float32; pois (double) is timed by build/tests/benchmarks/
deep_benchmark (BM_MlpPolicyForward/50000, BM_MlpPolicyForwardBackward/50000), started
from this script between PyTorch's rounds. CPU time of the measuring thread or process:
the machine may be shared.

    python3 tests/benchmarks/deep_pytorch_benchmark.py build/tests/benchmarks/deep_benchmark [--rounds 3]

Needs PyTorch (Debian: python3-torch, for Debian's /usr/bin/python3); exits with 77
("skipped") without it. Debian's python3-torch alone links the reference BLAS; with
libopenblas0-pthread installed, LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread
selects OpenBLAS for this run (the BLAS in use is printed).
"""
import argparse
import json
import statistics
import subprocess
import sys
import time

T = 50_000
SIZES = [4, 100, 50, 25, 1]


def torch_times(torch, dtype, repeats):
    """Median CPU seconds of a forward and of a forward+backward pass."""
    gen = torch.Generator().manual_seed(1)
    layers = []
    for i in range(len(SIZES) - 1):
        layers.append(torch.nn.Linear(SIZES[i], SIZES[i + 1], dtype=dtype))
        if i + 2 < len(SIZES):
            layers.append(torch.nn.Tanh())
    net = torch.nn.Sequential(*layers)
    x = torch.rand(T, SIZES[0], generator=gen, dtype=dtype) * 2 - 1
    u = torch.rand(T, SIZES[-1], generator=gen, dtype=dtype) * 2 - 1

    def forward():
        with torch.no_grad():
            return net(x.clamp(-5.0, 5.0))

    def forward_backward():
        for p in net.parameters():
            p.grad = None
        out = net(x.clamp(-5.0, 5.0))
        out.backward(u)

    result = {}
    for name, fn in (("forward", forward), ("forward+backward", forward_backward)):
        fn()  # warm-up
        samples = []
        for _ in range(repeats):
            t0 = time.process_time()
            fn()
            samples.append(time.process_time() - t0)
        result[name] = statistics.median(samples)
    return result


def pois_times(benchmark):
    """CPU seconds per call of pois's MlpPolicy forward and forward+backward at T = 50 000."""
    out = subprocess.run(
        [benchmark, "--benchmark_filter=MlpPolicyForward(Backward)?/50000$", "--benchmark_repetitions=5",
         "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    data = json.loads(out)
    result = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        name = "forward+backward" if "Backward" in b["run_name"] else "forward"
        result[name] = b["cpu_time"] * scale
    return result


def blas_library():
    """The BLAS this process loaded (Debian's python3-torch links libblas.so.3, whichever provides it)."""
    with open("/proc/self/maps") as maps:
        paths = {line.split()[-1] for line in maps if "blas" in line and "/" in line}
    return ", ".join(sorted(paths)) or "unknown"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("deep_benchmark", help="path to build/tests/benchmarks/deep_benchmark")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of (PyTorch, pois) measurements")
    parser.add_argument("--repeats", type=int, default=5, help="timed calls per PyTorch measurement")
    args = parser.parse_args()
    try:
        import torch
    except ImportError:
        print("skipped: PyTorch is not installed (Debian package python3-torch)")
        return 77
    torch.set_num_threads(1)
    torch.set_num_interop_threads(1)
    print(f"PyTorch {torch.__version__}, one thread; T = {T}, network {'-'.join(map(str, SIZES))} tanh; CPU time")
    print(f"BLAS: {blas_library()}")

    rows = []
    for r in range(args.rounds):
        t64 = torch_times(torch, torch.float64, args.repeats)
        p = pois_times(args.deep_benchmark)
        t32 = torch_times(torch, torch.float32, args.repeats)
        for what in ("forward", "forward+backward"):
            rows.append((r + 1, what, p[what], t64[what], t32[what]))

    print(f"{'round':>5} {'pass':>17} {'pois f64':>10} {'torch f64':>10} {'torch f32':>10} "
          f"{'f64 ratio':>10} {'f32 ratio':>10}")
    for r, what, p, t64, t32 in rows:
        print(f"{r:>5} {what:>17} {p * 1e3:>8.1f}ms {t64 * 1e3:>8.1f}ms {t32 * 1e3:>8.1f}ms "
              f"{t64 / p:>10.2f} {t32 / p:>10.2f}")
    print("ratio = PyTorch time / pois time (above 1: pois is faster)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
