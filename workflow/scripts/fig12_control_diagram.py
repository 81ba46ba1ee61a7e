"""Fig. 12: the PD position loop with the FK model as feedback, drawn from the config."""

from cablefk import files
from cablefk.files import rule_log
from cablefk.report import diagram, plots


def main(sm) -> None:
    c = sm.params.control
    fig, ax = plots.figure(figsize=(12, 4.2))
    ax.set_xlim(-0.2, 16.6)
    ax.set_ylim(-2.5, 2.0)
    ax.axis("off")
    y, yb = 0.0, -1.8
    ax.text(0.0, y, "desired\n$p_d(t)$\n(helix, eq. H)", ha="left", va="center", fontsize=8)
    r = diagram.junction(ax, 2.2, y)
    diagram.arrow(ax, (1.2, y), (2.2 - r, y))
    ax.text(2.2 - 0.36, y + 0.1, "+", fontsize=9)
    pd_half = diagram.block(ax, 4.0, y, f"PD: $k_p e + k_d\\,\\dot e$\n$k_p$ = {c['kp']} 1/s\n"
                    f"$k_d$ = {c['kd']}", w=2.1, h=1.0)
    diagram.arrow(ax, (2.2 + r, y), (4.0 - pd_half[0], y), "$e$")
    r2 = diagram.junction(ax, 6.1, y)
    diagram.arrow(ax, (4.0 + pd_half[0], y), (6.1 - r2, y))
    jac = diagram.block(ax, 8.3, y, "point-mass Jacobian\n$\\dot L = J(\\hat c)\\, v$\n"
                "(eq. J, $b_i$ = 0)", w=2.7, h=1.0)
    diagram.arrow(ax, (6.1 + r2, y), (8.3 - jac[0], y), "$v$ (m/s)", offset=(0.0, -0.33))
    integ = diagram.block(ax, 10.7, y, "$\\int dt$\n(winches)", w=1.2, h=0.8)
    diagram.arrow(ax, (8.3 + jac[0], y), (10.7 - integ[0], y), "$\\dot L$")
    robot = diagram.block(ax, 13.4, y, "robot: MuJoCo rigid\nbody, slack-able\ncables (6 DOF)",
                  w=2.6, h=1.0, fc="#fbefe9", ec="#8a3b12")
    diagram.arrow(ax, (10.7 + integ[0], y), (13.4 - robot[0], y), "$L_{cmd}$")
    diagram.arrow(ax, (13.4 + robot[0], y), (16.5, y), "true pose")
    if c["feedforward"]:
        ff = diagram.block(ax, 4.0, 1.45, "$d/dt$: feedforward $v_d$", w=2.6, h=0.55)
        diagram.line(ax, [(1.6, y), (1.6, 1.45), (4.0 - ff[0], 1.45)])
        diagram.line(ax, [(4.0 + ff[0], 1.45), (6.1, 1.45)])
        diagram.arrow(ax, (6.1, 1.45), (6.1, y + r2))
        ax.text(5.75, y + 0.22, "+", fontsize=9)
    # Feedback: measured lengths -> FK model -> estimated position.
    fk = diagram.block(ax, 10.7, yb, "FK model (LoLiMoT)\n$\\hat c$ = FK($L$)", w=2.8, h=0.8,
               fc="#eaf6ea", ec="#2f6b2f")
    diagram.line(ax, [(13.4, -robot[1]), (13.4, yb)])
    ax.text(13.5, -1.1, "measured $L$\n(encoders)", fontsize=8, va="center")
    diagram.arrow(ax, (13.4, yb), (10.7 + fk[0], yb))
    diagram.line(ax, [(10.7 - fk[0], yb), (2.2, yb)])
    diagram.arrow(ax, (2.2, yb), (2.2, y - r))
    ax.text(2.05, -0.95, "$\\hat c$", fontsize=9, ha="right")
    ax.text(2.3, y - 0.45, "−", fontsize=11)
    diagram.line(ax, [(8.3, yb), (8.3, -0.95)], ls=":")
    diagram.arrow(ax, (8.3, -0.95), (8.3, -jac[1]))
    ax.text(8.4, -0.8, "$\\hat c$", fontsize=8)
    ax.set_title(f"Fig. 12 (reproduced): PD position control with FK feedback at "
                 f"{c['rate']:g} Hz;  $L_{{k+1}} = L_k + \\Delta t\\, J(\\hat c_k)\\, v_k$",
                 fontsize=10)
    files.save_figure(fig, sm.output[0])
    plots.close(fig)


with rule_log(snakemake):  # noqa: F821
    main(snakemake)  # noqa: F821
