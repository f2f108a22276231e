#!/usr/bin/env python3
"""scipy peer of hialpha's LM-BR benchmark.

Reads the data set and the initial weights written by the Rust benchmark
(`cargo bench -p hialpha-train --bench lm_peer -- --out DIR`), fits the same 3-16-1 tanh
network with scipy.optimize.least_squares(method="lm") and an analytic Jacobian, logs the
time and training MSE at every residual evaluation, and compares the time to reach the
noise floor (MSE <= target_mse, written by the Rust side) with hialpha's (rust.json).

Network (same formula and parameter layout as train/src/nn/mlp.rs):
  s = (x - input_offset) * input_scale;  t = tanh(b1 + W1 s);  y = (b2 + w2 . t) * gain + offset
  theta = [W1 row-major (H x IN), b1 (H), w2 (H), b2].
"""
import json
import sys
import time

import numpy as np
from scipy.optimize import least_squares


def main(out_dir, max_nfev):
    meta = json.load(open(f"{out_dir}/network.json"))
    rust = json.load(open(f"{out_dir}/rust.json"))
    data = np.loadtxt(f"{out_dir}/data.csv", delimiter=",", skiprows=1)
    x, target = data[:, :3], data[:, 3]
    n_in, n_h = meta["n_inputs"], meta["n_hidden"]
    s = (x - np.array(meta["input_offset"])) * np.array(meta["input_scale"])
    gain, offset = meta["output_gain"], meta["output_offset"]
    theta0 = np.array(meta["theta0"])
    target_mse = meta["target_mse"]

    def unpack(th):
        w1 = th[: n_h * n_in].reshape(n_h, n_in)
        b1 = th[n_h * n_in : n_h * n_in + n_h]
        w2 = th[n_h * n_in + n_h : n_h * n_in + 2 * n_h]
        return w1, b1, w2, th[-1]

    log = []
    c0 = time.process_time()
    t0 = time.perf_counter()

    def residual(th):
        w1, b1, w2, b2 = unpack(th)
        t = np.tanh(s @ w1.T + b1)
        r = (b2 + t @ w2) * gain + offset - target
        log.append((time.perf_counter() - t0, time.process_time() - c0, float(np.mean(r * r))))
        return r

    def jacobian(th):
        w1, b1, w2, b2 = unpack(th)
        t = np.tanh(s @ w1.T + b1)
        d = gain * w2 * (1.0 - t * t)  # n x H
        jw1 = (d[:, :, None] * s[:, None, :]).reshape(len(s), n_h * n_in)
        return np.hstack([jw1, d, gain * t, np.full((len(s), 1), gain)])

    res = least_squares(residual, theta0, jac=jacobian, method="lm", max_nfev=max_nfev)
    total = time.perf_counter() - t0
    cpu = time.process_time() - c0
    hit = next((t for t, _, m in log if m <= target_mse), None)
    hit_cpu = next((c for _, c, m in log if m <= target_mse), None)
    best = min(m for _, _, m in log)
    peer = {
        "peer": "scipy.optimize.least_squares(method='lm'), analytic Jacobian",
        "scipy": __import__("scipy").__version__,
        "numpy": np.__version__,
        "evaluations": len(log),
        "njev": int(res.njev) if res.njev is not None else None,
        "total_s": total,
        "cpu_s": cpu,
        "best_mse": best,
        "time_to_target_s": hit,
        "cpu_to_target_s": hit_cpu,
        "status": int(res.status),
    }
    print(json.dumps(peer))
    r_t = rust["time_to_target_s"]
    print(
        f"\nnoise floor (realised noise variance) {meta['floor_mse']:.6e}; "
        f"target MSE {target_mse:.6e} (1 % above)"
    )
    print(
        f"hialpha LM-BR : {rust['epochs']} epochs, {rust['threads']} threads, "
        f"target reached at {r_t} s (CPU {rust['cpu_to_target_s']} s, epoch "
        f"{rust['target_epoch']}), stopped ({rust['stop']}) at {rust['wall_s']:.3f} s "
        f"(CPU {rust['cpu_s']} s), "
        f"final MSE {rust['final_mse']:.6e}"
    )
    print(
        f"scipy LM      : {len(log)} residual + {peer['njev']} Jacobian evaluations in "
        f"{total:.3f} s (CPU {cpu:.2f} s), best MSE {best:.6e}, target reached at {hit} s"
        f" (CPU {hit_cpu} s)"
    )
    if r_t is None:
        print("ratio: hialpha did not reach the target")
    elif hit is None:
        print(f"ratio (time to noise floor, scipy / hialpha): > {total / r_t:.1f} "
              f"(scipy had not reached it after {total:.1f} s)")
    else:
        print(f"ratio (wall time to noise floor, scipy / hialpha): {hit / r_t:.1f}")
        if rust.get("cpu_to_target_s") and hit_cpu:
            print(f"ratio (CPU time to noise floor, scipy / hialpha): "
                  f"{hit_cpu / rust['cpu_to_target_s']:.1f}")
    json.dump({"rust": rust, "peer": peer}, open(f"{out_dir}/comparison.json", "w"))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 200)
