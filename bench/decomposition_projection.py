#!/usr/bin/env python3
"""The multi-GPU projection of bench/results/decomposition.md: the expected step time of one
scene split over P GPUs, from the counts `hopper bench --decomposition` measures on CPU ranks
(ghosts G, refresh bytes B per step, steps per rebuild k of the largest sender), single-GPU
step times and link figures. Every input is a constant below, named as in the page's table.

    python3 bench/decomposition_projection.py
"""
W_PCIE = 50e9        # B/s per direction (PCIe Gen5 x16: 64 GB/s on the data sheets)
W_NVLINK = 450e9     # B/s per direction (NVLink 4, H100 SXM: 900 GB/s total)
W_HOST = 10e9        # B/s, an MPI copy through shared host memory (assumed)
T_FIX_HOST = 50e-6   # s per host-driven step: launches, synchronisations, allreduces (assumed)
T_FIX_DEV = 15e-6    # s per step of one graph with the exchange on the device (assumed)
S_SLOT = 1.1e3       # B per particle of a slot moved each way at a host rebuild
C_HOST = 1.5e-6      # s per owned particle of a host rebuild (measured on CPU ranks)


def t_gpu_funnel(n):
    """20.3 us at 5,000 particles (H100), 36.1 us at 40,000 (H200), linear between."""
    return max(20.3e-6, 20.3e-6 + (n - 5000) * (36.1e-6 - 20.3e-6) / 35000)


def t_gpu_box(n):
    """The million-particle box: 382.6 us (H200), proportional to the particles."""
    return max(20.3e-6, 382.6e-6 * n / 1e6)


# scene, N, one-GPU step [s], its T_gpu, then (P, G, B, k) of the largest sender
SCENES = [
    ("critical_theta77_N40k", 40000, 36.1e-6, t_gpu_funnel,
     [(2, 129, 9417, 1000), (4, 294, 19491, 1000), (8, 295, 21462, 1000)]),
    ("box_1M", 1000000, 382.6e-6, t_gpu_box,
     [(2, 14401, 1051273, 750), (4, 28802, 2102546, 750), (8, 28802, 2102546, 750)]),
    ("box_1M, METIS map", 1000000, 382.6e-6, t_gpu_box, [(8, 22205, 1593955, 750)]),
]


def main():
    print("| scene | GPUs | n = N/P + G | B (kB/step) | k | T_gpu(n) (us) | host path (us) | "
          "speed-up | efficiency | device path (us) | speed-up | efficiency |")
    print("|" + "---|" * 12)
    for name, N, t1, t_gpu, splits in SCENES:
        for P, G, B, k in splits:
            n = N / P + G
            comp = t_gpu(n)
            host = (comp + T_FIX_HOST + 2 * B / W_PCIE + B / W_HOST
                    + (C_HOST * N / P + 2 * S_SLOT * n / W_PCIE) / k)
            dev = comp + T_FIX_DEV + B / W_NVLINK
            print(f"| {name} | {P} | {N / P:.0f} + {G} | {B / 1e3:.1f} | {k} | {comp * 1e6:.1f} | "
                  f"{host * 1e6:.0f} | {t1 / host:.2f} | {t1 / host / P * 100:.0f} % | "
                  f"{dev * 1e6:.0f} | {t1 / dev:.2f} | {t1 / dev / P * 100:.0f} % |")


if __name__ == "__main__":
    main()
