"""Rich console output (tables and summaries); no computation here."""
from rich.console import Console
from rich.table import Table

console = Console(stderr=False)
err_console = Console(stderr=True)


def profile_summary(s: dict) -> None:
    t = Table(title="profile", show_header=False)
    for key, label, fmt in (("duration_s", "duration [s]", "{:.3f}"), ("length_m", "length [m]", "{:.6f}"),
                            ("peak_v_m_s", "peak v [m/s]", "{:.6f}"), ("peak_a_m_s2", "peak a [m/s^2]", "{:.6f}"),
                            ("peak_j_m_s3", "peak j [m/s^3]", "{:.6f}"), ("feedrate_error", "feedrate error", "{:.2e}"),
                            ("status", "planner status", "{}"), ("verified", "setpoints verified", "{}")):
        t.add_row(label, fmt.format(s[key]))
    console.print(t)
    if s["critical_points"]:
        c = Table(title="critical points")
        for col in ("u", "s [m]", "V_lim [m/s]", "binding"):
            c.add_column(col)
        for p in s["critical_points"]:
            c.add_row(f"{p['u']:.6f}", f"{p['s_m']:.6f}", f"{p['v_lim_m_s']:.6f}", p["binding"])
        console.print(c)
    g = Table(title="segments")
    for col in ("s start [m]", "s end [m]", "v start", "v peak", "v end [m/s]", "time [s]", "binds"):
        g.add_column(col)
    for seg in s["segments"]:
        g.add_row(*(f"{seg[k]:.4f}" for k in ("s_start_m", "s_end_m", "v_start_m_s", "v_peak_m_s", "v_end_m_s",
                                                "duration_s")), seg["binding"])
    console.print(g)
    for failure in s["verification_failures"]:
        err_console.print(f"[red]verification failed:[/red] {failure}")
