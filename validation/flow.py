"""The flow response: eps_p(tau) of smooth elliptic states, converged and against MUSIC; the v2 response of events.

    python validation/flow.py [--out docs/validation] [--response DIR ...]

1. The deformed Gaussian of ``spherio_cli.analysis.validation.deformed_gaussian`` (eps_2 = 0.2, sx = 2 fm,
   T0 = 0.4 GeV at the centre, at rest at tau0 = 0.6 fm, 2+1D, on [-10, 10]^2 fm, every particle kept) evolved to
   tau = 10 fm (RK2, dtau = h/4) with ieos 04 (massless pions, conformal), 03 (bag + pions, first order), 08
   (lattice QCD + HRG, crossover) and 02 (SPheRIO's first-order EOS with a resonance gas):
   - the convergence series: h = 1.6, 0.8, 0.4 fm with the spacing dx = h/4 (both halved twice);
   - the spacing series at h = 0.8 fm: h/dx = 1.6 (the manual's 25 x 25 sites with hxy 1), 2.5, 3.1 (the default
     option file's 50 x 50), 4;
   - MUSIC's eps_p(tau) on the same state with the same EOS, where tests/data/music/ has it (provenance in the files;
     for ieos 03 also MUSIC at dx = 0.3 fm, its own convergence).
   eps_p = sum (T^xx - T^yy + 2i T^xy) / sum (T^xx + T^yy) over the particles (``observe.momentum_anisotropy_vector``).
2. ``--response DIR ...``: finished runs (``spherio run optns/auau.optns --centrality 20-30 --events 20 ...``): per
   event the complex eps_2 of the IC (entropy-weighted, |eta_s| < 0.5) and the charged hadrons' flow vector of the
   merged Monte Carlo freeze-outs (|eta| < 0.8, 0.2 < pT < 5 GeV); v2{2} with its jackknife error
   (``spherio analyze``'s), the linear-response coefficient k = Re<v2 eps2*>/<|eps2|^2> and the Pearson
   correlation Re<V2 eps2*>/(v2{2} eps2{2}) (V2 = Q2/M unbiased per event, v2{2} the pair estimate).

   The convergence series also at eps_2 = 0.4 (spherio only).
Writes flow_gaussian.png, flow_gaussian_eps0.4.png, flow_spacing.png, flow_response.png (with --response) and
flow.md into the output folder. The Gaussian part takes about 15 minutes on two cores.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from spherio_cli.analysis.validation import deformed_gaussian, eps_p_history  # noqa: E402
from spherio_cli.eos import build  # noqa: E402
from spherio_cli.options import loads  # noqa: E402

MUSIC = ROOT / "tests" / "data" / "music"
EOS = {"04": "massless pions (conformal)", "03": "bag + pions (first order)", "08": "lattice + HRG (crossover)",
       "02": "SPheRIO's first order + resonance gas"}
# a tabulated EOS ends at its lowest T: the dilute edge leaves the EOM below this (it carries ~1e-5 of T^ij)
TEMPFINAL = {"02": 0.08, "08": 0.03}
TAUS = np.arange(1.0, 10.01, 1.0)


def save_panels(fig, axes, path: Path) -> None:
    """The |eps_p| panels' label and legend (on the first), then the figure into ``path``."""
    axes[0].set_ylabel("|eps_p|")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def history(ieos: str, h: float, dx: float, eps2: float = 0.2) -> tuple[np.ndarray, np.ndarray, float, int]:
    eos = build(loads(f"set ieos {ieos}", "flow.optns", ROOT))
    state = deformed_gaussian(eos, eps2, dx=dx, h=h, extent=10.0)
    t = time.perf_counter()
    tau, eps = eps_p_history(state, eos.kernel(), 10.0 + h / 2.0, s_cold=float(eos.s_range()[0]),
                             tempfinal=TEMPFINAL.get(ieos, 0.0))
    return tau, eps, time.perf_counter() - t, len(state.nu)


def at(tau: np.ndarray, eps: np.ndarray, taus: np.ndarray = TAUS) -> np.ndarray:
    return np.interp(taus, tau, np.abs(eps), right=np.nan)


def music(ieos: str, suffix: str = "") -> np.ndarray | None:
    path = MUSIC / f"gaussian_eos{ieos}_eps0.2{suffix}.dat"
    return np.loadtxt(path) if path.exists() else None


def gaussian(out: Path) -> list[str]:
    lines = ["## flow_gaussian.png: eps_p(tau) of a smooth elliptic Gaussian, converged and against MUSIC", "",
             "eps_2 = 0.2, sx = 2 fm, T0 = 0.4 GeV, at rest at tau0 = 0.6 fm, 2+1D, every particle kept; "
             "|eps_p| at tau = 1..10 fm. Convergence: h halved twice with dx = h/4; MUSIC: ideal, KT, dx = 0.2 fm, "
             "the same EOS as a table (tests/data/music/, provenance in each file).", ""]
    fig, axes = plt.subplots(1, 4, figsize=(16, 4), sharey=True)
    head = "| ieos | h [fm] | dx [fm] | particles | " + " | ".join(f"{t:.0f}" for t in TAUS) + " | time [s] |"
    rule = "|---" * (5 + TAUS.size) + "|"
    lines += [head, rule]
    summary: list[str] = []
    for ax, ieos in zip(axes, EOS, strict=True):
        for h in (1.6, 0.8, 0.4):
            tau, eps, secs, n = history(ieos, h, h / 4.0)
            ax.plot(tau, np.abs(eps), label=f"spherio h = {h:g} fm, dx = {h / 4:g} fm")
            finest = at(tau, eps)
            lines.append(f"| {ieos} | {h:g} | {h / 4:g} | {n} | " + " | ".join(f"{x:.4f}" for x in finest)
                         + f" | {secs:.0f} |")
        ref = music(ieos)
        if ref is not None:
            mag = np.interp(TAUS, ref[:, 0], np.hypot(ref[:, 1], ref[:, 2]))
            ax.plot(ref[:, 0], np.hypot(ref[:, 1], ref[:, 2]), "k--", label="MUSIC dx = 0.2 fm")
            lines.append(f"| {ieos} | MUSIC | 0.2 | grid | " + " | ".join(f"{x:.4f}" for x in mag) + " | |")
            lines.append(f"| {ieos} | 0.4 vs MUSIC | | | " + " | ".join(f"{x:+.1%}" for x in finest / mag - 1.0)
                         + " | |")
            dev = np.abs(finest / mag - 1.0)
            summary.append(f"- ieos {ieos}: spherio at h = 0.4 fm against MUSIC: at most {np.max(dev[1:6]):.1%} "
                           f"on tau = 2-6 fm, {np.max(dev[6:9]):.1%} on 7-9 fm")
        coarse = music(ieos, "_dx0.3")
        if coarse is not None:
            mag3 = np.hypot(coarse[:, 1], coarse[:, 2])
            ax.plot(coarse[:, 0], mag3, "k:", label="MUSIC dx = 0.3 fm")
            lines.append(f"| {ieos} | MUSIC | 0.3 | grid | " + " | ".join(f"{x:.4f}" for x in
                                                                        np.interp(TAUS, coarse[:, 0], mag3)) + " | |")
        ax.set_title(f"ieos {ieos}: {EOS[ieos]}", fontsize=9)
        ax.set_xlabel("tau [fm/c]")
    save_panels(fig, axes, out / "flow_gaussian.png")
    reading = [
        "", *summary, "",
        "Each EOS converges in h, the differences shrinking about fourfold per halving (second order). For the "
        "conformal and the crossover EOS spherio and MUSIC agree within their resolution at every time. For the "
        "first-order EOS (03, 02) they agree to tau ~ 6 fm; later, once most of the fluid has passed through the "
        "mixed phase, they part: for ieos 03 spherio's eps_p falls faster than MUSIC's, and MUSIC itself is not "
        "converged there (its dx = 0.3 fm run is 4-6% below its dx = 0.2 fm run at tau = 8-10 fm, so its converged "
        "value lies further up). The cause is the rarefaction shock that a first-order EOS forms where the mixed "
        "phase (c_s^2 = 0) turns into hadron gas (c_s^2 ~ 1/3): it makes entropy, a conservative grid code makes it, "
        "and ideal SPH in the entropy representation keeps each particle's entropy, so the particles that cross it "
        "ring with random velocities instead of heating; random motion adds to T^xx + T^yy alike and lowers eps_p. "
        "The 1D Riemann problem of README.md (first_order_riemann.png) shows it: fan and mixed plateau right to "
        "1.5%, the shock spread into a ramp, the hadron gas behind it with a velocity scatter of 18-30% that shrinks "
        "only slowly with h (tests/physics/test_first_order_riemann.py, a strict xfail). The dissipation that removes "
        "it (bulk viscosity near T_c) comes with viscous SPH. ieos 02 "
        "ends at 60 MeV: its particles below 80 MeV leave the sums, which biases "
        "its late-time eps_p against MUSIC's (every cell)."]
    return [*lines, *reading, ""]


def spacing(out: Path) -> list[str]:
    lines = ["## flow_spacing.png: the particle spacing at fixed h = 0.8 fm", "",
             "One SPH particle per lattice site: as the fluid expands the particles within 2h thin out, and below "
             "h/dx ~ 3 the late flow is lost. |eps_p| at tau = 1..10 fm, relative to h/dx = 4 in the last column "
             "(the largest deviation on tau = 2..10 fm):", "",
             "| ieos | h/dx | dx [fm] | " + " | ".join(f"{t:.0f}" for t in TAUS) + " | max dev |",
             "|---" * (4 + TAUS.size) + "|"]
    fig, axes = plt.subplots(1, 3, figsize=(12, 4), sharey=True)
    for ax, ieos in zip(axes, ("04", "03", "08"), strict=True):
        runs = {}
        for ratio in (4.0, 3.125, 2.5, 1.5625):
            tau, eps, _, _ = history(ieos, 0.8, 0.8 / ratio)
            runs[ratio] = (tau, eps)
            ax.plot(tau, np.abs(eps), label=f"h/dx = {ratio:.3g}")
        ref_tau, ref = runs[4.0]
        late = (ref_tau >= 2.0)
        for ratio, (tau, eps) in runs.items():
            dev = np.nanmax(np.abs(np.interp(ref_tau[late], tau, np.abs(eps)) / np.abs(ref[late]) - 1.0))
            lines.append(f"| {ieos} | {ratio:.3g} | {0.8 / ratio:.3g} | " + " | ".join(f"{x:.4f}" for x in
                                                                                 at(tau, eps)) + f" | {dev:.1%} |")
        ax.set_title(f"ieos {ieos}, h = 0.8 fm", fontsize=9)
        ax.set_xlabel("tau [fm/c]")
    save_panels(fig, axes, out / "flow_spacing.png")
    return [*lines, ""]


def lumpy(out: Path) -> list[str]:
    """One Glauber event (seed 11, 20-30%, 2+1D) on MUSIC's 151 x 151 grid, conformal EOS: spherio against MUSIC."""
    import subprocess
    import tempfile

    from spherio_cli.ic.build import initial_state
    from spherio_cli.state import SPHState

    ref = np.loadtxt(MUSIC / "lumpy_seed11_eos04.dat")
    lines = ["## A lumpy initial state against MUSIC", "",
             "Event 0 of seed 11 at 20-30% (b = 8.02 fm), 2+1D, made by `spherio ic generate` on MUSIC's grid (the "
             "command is in tests/data/music/lumpy_seed11_eos04.dat), ieos 04, every particle kept, hxy = 0.6 fm on "
             "the 0.2 fm lattice; |eps_p| and the angle arg(eps_p)/2 [rad]:", "",
             "| tau | " + " | ".join(f"{t:.0f}" for t in TAUS[1:]) + " |", "|---" * TAUS.size + "|"]
    with tempfile.TemporaryDirectory() as tmp:
        ico = Path(tmp) / "ev.ico"
        box = "--set xminico=-15.1 --set xmaxico=15.1 --set yminico=-15.1 --set ymaxico=15.1"
        args = (f"ic generate {ROOT / 'optns' / 'auau.optns'} --set idimension=2 --set nzico=1 --set seed=11 "
                f"--set bminim=bim20 --set bmaxim=bim30 --set nxico=151 --set nyico=151 {box} -o {ico}").split()
        subprocess.run([sys.executable, "-m", "spherio_cli", *args], check=True, capture_output=True)
        cfg = loads(f"set icomode 00\nfname ico {ico}\nset idimension 2\nset ieos 04\nset hxy 0.6\n"
                    "set tempfinal 1e-6\n", "lumpy.optns", tmp)
        eos = build(cfg)
        ini = initial_state(cfg, eos, np.random.default_rng(0))
    st, aside = ini.state, ini.aside
    if len(aside):
        def cat(a: np.ndarray, b: np.ndarray) -> np.ndarray:
            return np.concatenate([a, b])

        st = SPHState(st.tau, cat(st.pos, aside.pos), cat(st.u, aside.u), cat(st.nu, aside.nu),
                      cat(st.nb, aside.nb), cat(st.ns, aside.ns), cat(st.nq, aside.nq), st.dim, st.hxy, st.het,
                      cat(st.ident, aside.ident))
    tau, eps = eps_p_history(st, eos.kernel(), 10.3)
    ours = np.interp(TAUS[1:], tau, eps.real) + 1j * np.interp(TAUS[1:], tau, eps.imag)
    music_z = np.interp(TAUS[1:], ref[:, 0], ref[:, 1]) + 1j * np.interp(TAUS[1:], ref[:, 0], ref[:, 2])
    for name, z in (("MUSIC dx = 0.2 fm", music_z), ("spherio h = 0.6 fm", ours)):
        lines.append(f"| {name} | " + " | ".join(f"{abs(v):.4f} / {np.angle(v) / 2:+.3f}" for v in z) + " |")
    lines.append("| spherio / MUSIC - 1 | " + " | ".join(f"{x:+.1%}" for x in np.abs(ours) / np.abs(music_z) - 1.0)
                 + " |")
    lines += ["", "The first-order ieos 02 on the same event agrees to ~3.5% up to tau = 5 fm; later it depends on the "
              "particles that leave below 80 MeV (the table's end at 60 MeV; 7-11% of the entropy by 10 fm), which "
              "MUSIC keeps, so no comparison is quoted there.", ""]
    return lines


def stronger(out: Path) -> list[str]:
    """The convergence series of eps_2 = 0.4 (spherio only)."""
    lines = ["## flow_gaussian_eps0.4.png: the same at eps_2 = 0.4", "",
             "The deformed Gaussian with sy = sx sqrt(1.4/0.6); h halved twice with dx = h/4; |eps_p| at tau = 1..10 "
             "fm (no MUSIC run of this state):", "",
             "| ieos | h [fm] | " + " | ".join(f"{t:.0f}" for t in TAUS) + " |", "|---" * (2 + TAUS.size) + "|"]
    fig, axes = plt.subplots(1, 4, figsize=(16, 4), sharey=True)
    for ax, ieos in zip(axes, EOS, strict=True):
        for h in (1.6, 0.8, 0.4):
            tau, eps, _, _ = history(ieos, h, h / 4.0, eps2=0.4)
            ax.plot(tau, np.abs(eps), label=f"h = {h:g} fm, dx = {h / 4:g} fm")
            lines.append(f"| {ieos} | {h:g} | " + " | ".join(f"{x:.4f}" for x in at(tau, eps)) + " |")
        ax.set_title(f"ieos {ieos}, eps_2 = 0.4", fontsize=9)
        ax.set_xlabel("tau [fm/c]")
    save_panels(fig, axes, out / "flow_gaussian_eps0.4.png")
    return [*lines, ""]


def event_vectors(folder: Path) -> dict[str, np.ndarray]:
    """Per event of a run: b, the IC's complex eps_2 and the charged hadrons' Q_2 and M of the merged samplings."""
    import h5py

    from spherio_cli.emission.observables import _charged
    from spherio_cli.hadrons.species import load_species

    species = load_species()
    rows: dict[str, list] = {"b": [], "eps2": [], "q2": [], "m": []}
    with h5py.File(folder / "spherio.h5", "r") as f:
        for key in sorted(f["events"]):
            ev = f["events"][key]
            if ev.attrs.get("status") != "ok" or "hadrons" not in ev:
                continue
            ic = ev["ic"]
            x, y, s = ic["xx"][:], ic["yy"][:], ic["ss"][:]
            sel = np.abs(ic["et"][:]) < 0.5 if "et" in ic else np.ones(s.size, dtype=bool)
            w = s[sel]
            x0, y0 = np.average(x[sel], weights=w), np.average(y[sel], weights=w)
            z = (x[sel] - x0) + 1j * (y[sel] - y0)
            rows["eps2"].append(-np.sum(w * z**2) / np.sum(w * np.abs(z) ** 2))
            q, m = 0j, 0
            for fz in ev["hadrons"].values():
                keep = ~fz["decayed"][:]
                p = fz["p"][:][keep]
                pt = np.hypot(p[:, 1], p[:, 2])
                pabs = np.sqrt(pt**2 + p[:, 3] ** 2)
                eta = 0.5 * np.log((pabs + p[:, 3]) / np.maximum(pabs - p[:, 3], 1e-300))
                ch = _charged(species, fz["pdg"][:][keep]) != 0
                use = ch & (np.abs(eta) < 0.8) & (pt > 0.2) & (pt < 5.0)
                q += np.sum(np.exp(2j * np.arctan2(p[use, 2], p[use, 1])))
                m += int(use.sum())
            rows["b"].append(float(ev.attrs["b"]))
            rows["q2"].append(q)
            rows["m"].append(m)
    return {k: np.asarray(v) for k, v in rows.items()}


def _estimate(d: dict[str, np.ndarray], idx: np.ndarray) -> np.ndarray:
    """eps2{2}, v2{2}, k, the correlation of the events idx."""
    e, q, m = d["eps2"][idx], d["q2"][idx], d["m"][idx]
    two = np.sum(np.abs(q) ** 2 - m) / np.sum(m * (m - 1.0))
    cross = np.mean((q / m * np.conj(e)).real)
    e2 = np.sqrt(np.mean(np.abs(e) ** 2))
    v22 = np.sqrt(max(two, 0.0))
    return np.array([e2, v22, cross / e2**2, cross / (v22 * e2)])


def response(folders: list[Path], out: Path) -> list[str]:
    lines = ["## flow_response.png: the v2 response of Au+Au events at 20-30%", "",
             "Per event: eps_2 of the IC (entropy-weighted, |eta_s| < 0.5, complex) and the charged hadrons' V_2 = "
             "Q_2/M of the merged Monte Carlo freeze-outs (|eta| < 0.8, 0.2 < pT < 5 GeV). v2{2} = sqrt(<<2>>) "
             "(pair-weighted, the merged samplings' pairs); k = Re<V2 eps2*>/<|eps2|^2>; the correlation "
             "Re<V2 eps2*>/(v2{2} eps2{2}); errors: delete-one jackknife over events. The runs: `spherio run "
             "optns/auau.optns --centrality 20-30 --events 20 --set seed=77` (the default job: ibugflg 20, ieos 02, "
             "10 freeze-outs per event), the same with `--set ibugflg=00 --set ieos=08` (the preset 20 forces ieos "
             "02), each on the default 50 x 50 lattice and on the manual's 25 x 25 (`--set nxico=25 --set "
             "nyico=25`).", "",
             "| run | events | eps2{2} | v2{2} | k | correlation |", "|---|---|---|---|---|---|"]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for folder in folders:
        d = event_vectors(folder)
        n = d["b"].size

        full = _estimate(d, np.arange(n))
        jack = np.array([_estimate(d, np.delete(np.arange(n), i)) for i in range(n)])
        err = np.sqrt((n - 1) / n * np.sum((jack - jack.mean(axis=0)) ** 2, axis=0))
        cells = " | ".join(f"{a:.4f} +- {b:.4f}" for a, b in zip(full, err, strict=True))
        lines.append(f"| {folder.name} | {n} | {cells} |")
        ax.plot(np.abs(d["eps2"]), (d["q2"] / d["m"] * np.conj(d["eps2"]) / np.abs(d["eps2"])).real, "o",
                label=f"{folder.name}: k = {full[2]:.3f}")
    ax.set_xlabel("|eps_2|")
    ax.set_ylabel("V_2 projected on the eps_2 plane")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "flow_response.png", dpi=110)
    plt.close(fig)
    return [*lines, ""]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "validation"))
    ap.add_argument("--response", nargs="*", default=[], help="finished run folders for the v2 response")
    ap.add_argument("--skip-gaussian", action="store_true", help="only the response (keeps the figures there)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = ["# The flow response (generated by validation/flow.py)", ""]
    if not args.skip_gaussian:
        lines += gaussian(out) + stronger(out) + spacing(out) + lumpy(out)
    if args.response:
        lines += response([Path(p) for p in args.response], out)
    name = "flow.md" if not args.skip_gaussian else "flow_response.md"
    (out / name).write_text("\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
