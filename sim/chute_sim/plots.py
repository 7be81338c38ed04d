"""PNG plots of a run, like seed 000 Figs 15, 16, 18 and 20 (rocket displacement/velocity, member forces)."""

from __future__ import annotations

from pathlib import Path

from chute_sim.simulation import TENSION_KEYS, History


def write_plots(history: History, out_dir: str | Path, title: str = "") -> list[Path]:
    """Write rocket_displacement.png (Fig. 15), rocket_velocity.png (Fig. 16), member_forces.png (Figs 18/20)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t = history.array("t_s")
    paths = []

    def save(fig, name: str) -> None:
        p = out / name
        fig.tight_layout()
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, history.array("rocket_displacement_m"), label="rocket displacement")
    ax.plot(t, history.array("deployed_length_m"), "--", label="length out of the container")
    ax.set_xlabel("time since fire / s")
    ax.set_ylabel("rocket: distance travelled from its start in the tube\nlength out of the container / m")
    ax.set_title(f"{title} — rocket displacement (cf. seed 000 Fig. 15)")
    ax.grid(True)
    ax.legend()
    save(fig, "rocket_displacement.png")

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, history.array("rocket_speed_mps"), label="rocket speed")
    ax.plot(t, history.array("rocket_vz_mps"), "-.", label="rocket vertical velocity")
    ax.plot(t, history.array("payout_speed_mps"), ":", label="pay-out speed u")
    ax.set_xlabel("time since fire / s")
    ax.set_ylabel("speed, velocity / (m/s)")
    ax.set_title(f"{title} — rocket velocity (cf. seed 000 Fig. 16)")
    ax.grid(True)
    ax.legend()
    save(fig, "rocket_velocity.png")

    fig, axes = plt.subplots(len(TENSION_KEYS), 1, figsize=(7, 10), sharex=True)
    for ax, k in zip(axes, TENSION_KEYS):
        ax.plot(t, history.array(f"tension_{k}_max_n"), lw=1.0, label="max per sample interval")
        ax.plot(t, history.array(f"tension_{k}_n"), lw=0.5, alpha=0.6, label="at the sample")
        ax.set_ylabel(f"{k}\ntension / N", fontsize=8)
        ax.grid(True)
    axes[0].set_title(f"{title} — member forces (cf. seed 000 Figs 18, 20)")
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("time since fire / s")
    save(fig, "member_forces.png")
    return paths
