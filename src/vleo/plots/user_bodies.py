"""The user-body figure: drag and lifetime change of each user body beside the reference and the best
optimised design, per surface (aligned flight), with one-standard-error bars."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from vleo.io import atomic_path


def plot_user_bodies(table: pd.DataFrame, all_cases: pd.DataFrame, path, title: str = "User bodies") -> None:
    """table: vleo.study.user_bodies_table.user_bodies_table; all_cases for the comparison bodies' error bars."""
    aligned = table[np.isclose(table["aoa_deg"].astype(float), 0.0)]
    surfaces = sorted(aligned["alpha_t=g"].unique(), reverse=True)
    series = [(lab, aligned[aligned["label"] == lab]) for lab in aligned["label"].unique()]
    fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(10, 4))
    idx = all_cases.set_index("case")

    def comparison(kind):
        d, de, t, te = [], [], [], []
        for s in surfaces:
            r = aligned[aligned["alpha_t=g"] == s].iloc[0]
            body = "reference" if kind == "reference" else r.get("best_body_id")
            case = f"{body}_at{s}_g{s}_aoa0"
            if isinstance(body, str) and case in idx.index:
                c = idx.loc[case]
                d, de = d + [c.drag_N], de + [c.drag_stderr_N]
                t, te = t + [c.dlifetime_pct], te + [c.dlifetime_stderr_pct]
            else:
                d, de, t, te = d + [np.nan], de + [0], t + [np.nan], te + [0]
        return d, de, t, te

    groups = [(lab, list(g.set_index("alpha_t=g").reindex(surfaces)["drag_N"]),
               list(g.set_index("alpha_t=g").reindex(surfaces)["drag_stderr_N"]),
               list(g.set_index("alpha_t=g").reindex(surfaces)["dlifetime_pct"]),
               list(g.set_index("alpha_t=g").reindex(surfaces)["dlifetime_stderr_pct"])) for lab, g in series]
    groups += [("reference", *comparison("reference")), ("best optimised", *comparison("best"))]
    x = np.arange(len(surfaces))
    w = 0.8 / len(groups)
    palette = ["tab:green", "tab:orange", "tab:purple", "tab:red", "tab:brown", "tab:olive", "tab:cyan"]
    for k, (lab, d, de, t, te) in enumerate(groups):
        colour = "0.5" if lab == "reference" else "tab:blue" if lab == "best optimised" else palette[k % 7]
        ax_d.bar(x + k * w, d, w, yerr=de, label=lab, color=colour, capsize=2)
        ax_t.bar(x + k * w, t, w, yerr=te, label=lab, color=colour, capsize=2)
    for ax, ylabel in ((ax_d, "drag / N"), (ax_t, r"$\Delta t_L$ vs reference (0.95) / %")):
        ax.set_xticks(x + 0.4 - w / 2, [rf"$\alpha_T = g$ = {s}" for s in surfaces])
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3, axis="y")
    ax_d.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=130, bbox_inches="tight", format="png")
    plt.close(fig)
