"""The speed sweep's table and plots (`speed_sweep`)."""

from __future__ import annotations

from pathlib import Path

from xt28_metrics.exposure import A8_ACTION_M_S2, VDV_ACTION_M_S175
from xt28_opt.study.report import SYSTEM_LABELS, pyplot, save_figure


def _label(system: str) -> str:
    return SYSTEM_LABELS.get(system, system)


def sweep_markdown(highest: dict[str, dict[str, dict]], hours: float) -> str:
    """Each terrain's systems: the highest compliant swept speed, what the next exceeds and
    where it crosses its action value."""
    lines = []
    for terrain, systems in highest.items():
        lines += [f"### {terrain}: the highest speed under the action values for {hours:g} h",
                  "", "| system | highest compliant speed (m/s) | next speed exceeds | "
                  "crossing (m/s) |", "|---|---|---|---|"]  # fmt: skip
        for system, found in systems.items():
            best, crossing = found["highest_compliant_m_s"], found["crossing_m_s"]
            lines.append(f"| {_label(system)} | {'none' if best is None else f'{best:g}'} | "
                         f"{found['exceeds'] or '(none swept)'} | "
                         f"{'' if crossing is None else f'{crossing:.2f}'} |")  # fmt: skip
        lines.append("")
    return "\n".join(lines)


def plot_sweep(rows: list[dict], terrain: str, hours: float, path: Path) -> Path:
    """a_v, the day's A(8) and VDV, and Nt against speed, one line per system, the Directive's
    action values dashed."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    panels = (("a_v_m_s2", "a_v (m/s²)", None), ("a8_m_s2", f"A(8) for {hours:g} h (m/s²)",
              A8_ACTION_M_S2), ("vdv_day_m_s175", f"VDV for {hours:g} h (m/s^1.75)",
              VDV_ACTION_M_S175), ("nt_kn", "Nt (kN)", None))  # fmt: skip
    systems = list(dict.fromkeys(r["system"] for r in rows))
    for ax, (column, label, action) in zip(axes.flat, panels, strict=True):
        for i, system in enumerate(systems):
            points = sorted((r["speed_m_s"], r[column]) for r in rows
                            if r["system"] == system and r[column] is not None)  # fmt: skip
            if points:
                xs, ys = zip(*points, strict=True)
                ax.plot(xs, ys, "o-", color=f"C{i}", label=_label(system))
        if action is not None:
            ax.axhline(action, color="k", ls="--", lw=0.8, label="action value")
        ax.set(ylabel=label)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set(xlabel="forward speed (m/s)")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"{terrain}: ride and wheel loads against speed")
    save_figure(plt, fig, path)
    return path
